// Seeded scenes for the PnP tests: a distorted camera like the real data's,
// random camera poses looking at planar (board) and non-planar point sets,
// pixel noise, and the pose error measures.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/pnp.hpp>
#include <didslam/rotation.hpp>

#include <cmath>
#include <random>

#include "pnp/pnp_detail.hpp"

namespace didslam::test {

/// The calibration of /work/shared/data/vamr_checkerboard (752x480, strong
/// barrel distortion), in scalar S.
template <typename S>
CameraModel<S> vamrCamera() {
  CameraIntrinsics<S> k;
  k.width = 752;
  k.height = 480;
  k.fx = S(420.506712);
  k.fy = S(420.610940);
  k.cx = S(355.208298);
  k.cy = S(250.336787);
  k.k1 = S(-0.2966);
  k.k2 = S(0.0808);
  CameraModel<S> cam;
  (void)cam.init(k);
  return cam;
}

/// A scene: the true pose and the reference points with their pixels.
struct Scene {
  Pose<double> T_WC;
  ReferencePoint<double> points[kPnPMaxPoints];
  int n = 0;
};

enum class Layout { kPlanar, kNonPlanar };

/// Rotation taking camera to world for a camera at r_WC looking at target,
/// rolled by roll_rad about its optical axis.
inline Mat3<double> lookAt(const Vec3<double>& r_WC, const Vec3<double>& target, double roll_rad) {
  const Vec3<double> z = (target - r_WC).normalized();
  Vec3<double> up(0, 1, 0);
  if (std::fabs(z.dot(up)) > 0.9) up = Vec3<double>(1, 0, 0);
  const Vec3<double> x = up.cross(z).normalized();
  const Vec3<double> y = z.cross(x);
  Mat3<double> R_WC;
  R_WC << x, y, z;
  const Mat3<double> R_roll =
      rotationMatrix<double>(quatFromRotationVector<double>(Vec3<double>(0, 0, roll_rad), nullptr));
  return R_WC * R_roll;
}

/// n points (planar: on the board plane Z = 0 inside 0.32 x 0.20 m, like the
/// real board; non-planar: in a 0.3 x 0.2 x 0.2 m box), seen by a camera
/// 0.35-0.8 m away within 35 degrees of the board normal, all projecting at
/// least 10 px inside the image. Pixels carry N(0, sigma_px^2) noise per
/// coordinate (kept inside the image).
inline Scene makeScene(std::mt19937& rng, Layout layout, int n, double sigma_px,
                       const CameraModel<double>& cam) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (;;) {
    Scene s;
    s.n = n;
    for (int j = 0; j < n; ++j) {
      const double z = layout == Layout::kPlanar ? 0.0 : 0.2 * u01(rng);
      s.points[j].X_W = Vec3<double>(0.32 * u01(rng), 0.20 * u01(rng), z);
    }
    const Vec3<double> centre(0.16, 0.10, layout == Layout::kPlanar ? 0.0 : 0.1);
    const double dist = 0.35 + 0.45 * u01(rng);
    const double tilt = 35.0 * M_PI / 180.0 * std::sqrt(u01(rng));
    const double azimuth = 2.0 * M_PI * u01(rng);
    // The camera at Z < 0 looking towards +Z, as in the real data.
    const Vec3<double> dir(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                           -std::cos(tilt));
    s.T_WC.r_WC = centre + dist * dir;
    const Vec3<double> target = centre + 0.03 * Vec3<double>(u01(rng) - 0.5, u01(rng) - 0.5, 0.0);
    const Mat3<double> R_WC = lookAt(s.T_WC.r_WC, target, 2.0 * M_PI * u01(rng));
    s.T_WC.q_WC = pnp::quatFromRotationMatrix<double>(R_WC);
    bool visible = true;
    for (int j = 0; j < n && visible; ++j) {
      const Vec3<double> p_C = R_WC.transpose() * (s.points[j].X_W - s.T_WC.r_WC);
      Vec2<double> uv;
      if (cam.project(p_C, uv, nullptr) != Status::kOk || !cam.inImage(uv, 10.0)) {
        visible = false;
        break;
      }
      uv += sigma_px * Vec2<double>(noise(rng), noise(rng));
      if (!cam.inImage(uv, 0.0)) visible = false;
      s.points[j].uv = uv;
    }
    if (visible) return s;
  }
}

/// The world-to-camera pose of T_WC.
template <typename S>
pnp::PoseCW<S> toPoseCW(const Pose<S>& T_WC) {
  pnp::PoseCW<S> p;
  p.q_CW = Quat<S>(T_WC.q_WC(0), -T_WC.q_WC(1), -T_WC.q_WC(2), -T_WC.q_WC(3));
  p.t_C = -(rotationMatrix(T_WC.q_WC).transpose() * T_WC.r_WC);
  return p;
}

/// Angle of R(a)^T R(b), radians.
inline double rotationError(const Quat<double>& a, const Quat<double>& b) {
  const double c = std::fabs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::min(1.0, c));
}

template <typename S>
Pose<double> toDouble(const Pose<S>& p) {
  Pose<double> d;
  d.r_WC = p.r_WC.template cast<double>();
  d.q_WC = p.q_WC.template cast<double>();
  return d;
}

template <typename S>
void castPoints(const Scene& s, ReferencePoint<S>* out) {
  for (int j = 0; j < s.n; ++j) {
    out[j].X_W = s.points[j].X_W.cast<S>();
    out[j].uv = s.points[j].uv.cast<S>();
  }
}

/// The perturbation delta (pnp::perturbPose) taking the true pose to the
/// estimate, and the Gauss–Newton information J^T J / sigma^2 at the true
/// pose: with pixel noise sigma, delta ~ N(0, info^-1) to first order, so
/// delta^T info delta ~ chi-square(6).
inline double mahalanobis2(const CameraModel<double>& cam, const Scene& s,
                           const Pose<double>& estimate, double sigma_px) {
  const pnp::PoseCW<double> T = toPoseCW(s.T_WC), E = toPoseCW(estimate);
  const Quat<double> dq = quatMultiply<double>(
      E.q_CW, Quat<double>(T.q_CW(0), -T.q_CW(1), -T.q_CW(2), -T.q_CW(3)));
  Vec6<double> delta;
  delta.head<3>() = rotationVectorFromQuat<double>(dq(0) < 0 ? Quat<double>(-dq) : dq);
  delta.tail<3>() = E.t_C - rotationMatrix<double>(dq) * T.t_C;
  const Mat3<double> R_CW = rotationMatrix(T.q_CW);
  Mat6<double> info = Mat6<double>::Zero();
  for (int j = 0; j < s.n; ++j) {
    Vec2<double> uv;
    Mat<double, 2, 6> J;
    if (pnp::reprojectPoint(cam, R_CW, T.t_C, s.points[j].X_W, &uv, &J) != Status::kOk)
      return 1e300;
    info += J.transpose() * J;
  }
  info /= sigma_px * sigma_px;
  return delta.dot(info * delta);
}

}  // namespace didslam::test
