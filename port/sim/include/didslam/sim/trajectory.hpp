// Trajectories of the synthetic camera: exact poses T_WC as closed-form
// functions of time, so the ground truth of every frame is exact.
#pragma once

#include <didslam/pose.hpp>

namespace didslam::sim {

enum class TrajectoryKind : unsigned char {
  /// The paper's rail guide: back and forth along x over kRailLength_m with
  /// near-constant speed on each leg and smooth reversals (period
  /// kRailPeriod_s), a fixed mount tilt, and a slight yaw proportional to the
  /// rail position (a constant slow turn on each leg).
  kRail,
  /// Hand-held: position and orientation are sums of low-frequency sinusoids
  /// about the start pose (fixed amplitudes, frequencies and phases — the same
  /// path for every seed, checked once to stay inside the room looking at
  /// surfaces 1–4 m away).
  kHandHeld,
};

constexpr double kRailLength_m = 1.0;
constexpr double kRailPeriod_s = 10.0;

/// T_WC at time t_s (seconds from the first frame). Both start with the
/// marker in view.
Pose<double> trajectoryPose(TrajectoryKind kind, double t_s);

}  // namespace didslam::sim
