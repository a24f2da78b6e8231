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
  /// A drone's sweep: flies back and forth across the room (at most 0.51 m/s)
  /// while its view turns from the front wall to either side wall and back
  /// (yaw up to 80 degrees, at most 43 degrees/s at 15 fps), so every feature
  /// leaves the image and the map is replaced several times a minute: the
  /// metric scale must pass from one generation of features to the next.
  /// Starts at rest, facing the marker.
  kSweep,
};

constexpr double kRailLength_m = 1.0;
constexpr double kRailPeriod_s = 10.0;

/// T_WC at time t_s (seconds from the first frame). Both start with the
/// marker in view.
Pose<double> trajectoryPose(TrajectoryKind kind, double t_s);

/// A violent shake (a scenario that breaks tracking): from frame `frame` on,
/// the camera is turned by `degrees` about its own y axis (a pan; y points
/// down, so a positive angle turns the optical axis to the right), between
/// two frames, for `frames` frames, then turned back between two frames;
/// frames == 0 keeps it turned to the end. frame < 0: no shake.
struct TrajectoryShake {
  int frame = -1;
  double degrees = 0.0;
  int frames = 0;

  bool active(int index) const {
    return frame >= 0 && index >= frame && (frames == 0 || index < frame + frames);
  }
};

/// T_WC turned by the shake when it is active at frame `index`: the turn is
/// applied in the camera frame (q_WC * q_y), so the camera centre stays put
/// and the jump is a pure rotation of |degrees|.
Pose<double> shakenPose(const Pose<double>& T_WC, const TrajectoryShake& shake, int index);

}  // namespace didslam::sim
