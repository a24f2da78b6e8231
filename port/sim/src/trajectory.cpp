// Closed-form trajectories: the rail guide, a hand-held wander and a drone's sweep.
#include <didslam/rotation.hpp>
#include <didslam/sim/trajectory.hpp>

#include <cmath>

namespace didslam::sim {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kDeg = 0.017453292519943295;

Quat<double> axisAngle(int axis, double angle_rad) {
  Vec3<double> u = Vec3<double>::Zero();
  u(axis) = angle_rad;
  return quatFromRotationVector<double>(u, nullptr);
}

// The camera's mount: pitched 6 degrees down (y is down, so a negative
// rotation about x tilts the optical axis towards the floor) so the floor
// enters the lower image and the depths vary across it, and rolled 1 degree,
// as a real mount never is level.
Quat<double> mount() { return quatMultiply(axisAngle(0, -6.0 * kDeg), axisAngle(2, 1.0 * kDeg)); }

// One sinusoid a (sin(2 pi f t + phi) - sin(phi)): zero at t = 0, so the
// start pose (and the marker in view) does not depend on the terms.
struct Wave {
  double amplitude, frequency_hz, phase_rad;
};
double sumWaves(const Wave* waves, int n, double t_s) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    sum += waves[i].amplitude *
           (std::sin(kTwoPi * waves[i].frequency_hz * t_s + waves[i].phase_rad) - std::sin(waves[i].phase_rad));
  return sum;
}

Pose<double> rail(double t_s) {
  // s(t) = L/2 (1 - asin(k cos wt) / asin(k)): a triangle wave as k -> 1;
  // k = 0.97 keeps the legs almost straight in time (about 0.23 m/s) and
  // rounds the reversals over about a second, as a hand pushing a carriage.
  constexpr double k = 0.97;
  const double w = kTwoPi / kRailPeriod_s;
  const double s = 0.5 * kRailLength_m * (1.0 - std::asin(k * std::cos(w * t_s)) / std::asin(k));
  Pose<double> T_WC;
  T_WC.r_WC = Vec3<double>(-0.5 * kRailLength_m + s, 0.0, 0.0);
  // Yaw +4 degrees at the left end (towards the marker), -2 at the right.
  const double yaw = (4.0 - 6.0 * s / kRailLength_m) * kDeg;
  T_WC.q_WC = quatMultiply(axisAngle(1, yaw), mount());
  return T_WC;
}

Pose<double> handHeld(double t_s) {
  // Metres and radians; frequencies 0.08–0.6 Hz, a hand that drifts and sways.
  static constexpr Wave kX[] = {{0.20, 0.11, 0.3}, {0.07, 0.37, 1.9}};
  static constexpr Wave kY[] = {{0.06, 0.17, 2.2}, {0.03, 0.53, 0.7}};
  static constexpr Wave kZ[] = {{0.10, 0.08, 4.1}, {0.04, 0.29, 5.3}};
  static constexpr Wave kPitch[] = {{0.06, 0.13, 0.9}, {0.02, 0.41, 3.3}};
  static constexpr Wave kYaw[] = {{0.12, 0.09, 2.7}, {0.03, 0.33, 1.1}};
  static constexpr Wave kRoll[] = {{0.04, 0.21, 5.9}, {0.015, 0.61, 0.4}};
  Pose<double> T_WC;
  T_WC.r_WC = Vec3<double>(sumWaves(kX, 2, t_s), sumWaves(kY, 2, t_s), sumWaves(kZ, 2, t_s));
  // The sway is a rotation vector in the mounted camera's frame (right
  // multiplication, as the filter's own orientation increments, Eq. 5).
  const Vec3<double> u(sumWaves(kPitch, 2, t_s), sumWaves(kYaw, 2, t_s), sumWaves(kRoll, 2, t_s));
  T_WC.q_WC = quatMultiply(mount(), quatFromRotationVector<double>(u, nullptr));
  return T_WC;
}

Pose<double> sweep(double t_s) {
  // Each motion is a sinusoid faded in over the first kFade_s by a smoothstep
  // (zero value and rate at t = 0: the start is at rest, facing the marker).
  constexpr double kFade_s = 4.0;
  const double u = t_s >= kFade_s ? 1.0 : (t_s <= 0.0 ? 0.0 : t_s / kFade_s);
  const double fade = u * u * (3.0 - 2.0 * u);
  // The view turns to the right wall and to the left one every 12 s (80
  // degrees either way, at most 43 degrees/s at 15 fps), out of sight of the front
  // wall's features for about 4 s each time, longer than a feature's age_max.
  const double yaw = fade * 80.0 * kDeg * std::sin(kTwoPi * t_s / 12.0);
  const double pitch = fade * 8.0 * kDeg * std::sin(kTwoPi * t_s / 7.0 + 0.5);
  // Across the room and towards the front wall and back: at most 0.51 m/s
  // (test_trajectory), as a drone in a room.
  Pose<double> T_WC;
  T_WC.r_WC = Vec3<double>(fade * 0.6 * std::sin(kTwoPi * t_s / 9.0),
                           fade * 0.15 * std::sin(kTwoPi * t_s / 5.0),
                           fade * 0.5 * std::sin(kTwoPi * t_s / 13.0 + 1.0));
  T_WC.q_WC = quatMultiply(axisAngle(1, yaw), quatMultiply(mount(), axisAngle(0, pitch)));
  return T_WC;
}

}  // namespace

Pose<double> trajectoryPose(TrajectoryKind kind, double t_s) {
  switch (kind) {
    case TrajectoryKind::kRail: return rail(t_s);
    case TrajectoryKind::kHandHeld: return handHeld(t_s);
    case TrajectoryKind::kSweep: return sweep(t_s);
  }
  return rail(t_s);
}

Pose<double> shakenPose(const Pose<double>& T_WC, const TrajectoryShake& shake, int index) {
  if (!shake.active(index)) return T_WC;
  Pose<double> turned = T_WC;
  turned.q_WC = quatMultiply(T_WC.q_WC, axisAngle(1, shake.degrees * kDeg));
  return turned;
}

}  // namespace didslam::sim
