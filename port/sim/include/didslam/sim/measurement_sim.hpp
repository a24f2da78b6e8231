// MeasurementSim: the measurement-level simulation of a monocular EKF SLAM
// run — known 3-D points, a smooth 6-DoF trajectory drawn from the filter's
// own motion model (so the model is exactly right and a consistent filter's
// NEES follows its chi-square law), and pixels with Gaussian noise.
//
// World W: y points down, the camera starts at the origin looking along +z.
// The truth is kept in double whatever scalar the filter uses.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/motion_model.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>
#include <didslam/sim/random.hpp>

namespace didslam::sim {

struct MeasurementSimParams {
  int points = 24;            ///< 3-D points in the scene (<= kMaxPoints)
  double fps = 15.0;          ///< frame rate, as the paper
  double sigma_px = 1.0;      ///< pixel noise, as the paper's R_uv
  double sigma_a = 0.2;       ///< m/s², true and modelled acceleration noise
  double sigma_alpha = 0.05;  ///< rad/s²
  // Prior of the initial camera state (the filter's P0).
  double sigma_r0 = 0.05;     ///< m
  double sigma_q0 = 0.02;     ///< rad, per axis of the rotation error
  double sigma_v0 = 0.05;     ///< m/s
  double sigma_w0 = 0.02;     ///< rad/s
  // Prior of each point, in its inverse-depth coding (anchor at the true
  // initial camera centre): anchor, angles, and rho relative to rho.
  double sigma_anchor = 1e-3;   ///< m
  double sigma_angle = 1e-3;    ///< rad
  double sigma_rho_rel = 0.01;  ///< sigma_rho / rho
};

template <int kMaxPoints>
class MeasurementSim {
 public:
  using L = StateLayout;

  /// A new scene and trajectory from a seed. Returns false when the
  /// parameters are out of range (points not in 1..kMaxPoints, fps <= 0).
  bool init(const MeasurementSimParams& params, unsigned long long seed) {
    if (params.points < 1 || params.points > kMaxPoints || !(params.fps > 0)) return false;
    p_ = params;
    rng_ = Random(seed);
    CameraIntrinsics<double> k;
    k.width = 640;
    k.height = 480;
    k.fx = k.fy = 320.0;
    k.cx = 319.5;
    k.cy = 239.5;
    k.k1 = -0.12;
    k.k2 = 0.02;
    if (camera_.init(k) != Status::kOk) return false;
    for (int j = 0; j < p_.points; ++j)
      points_[j] = Vec3<double>(rng_.uniform(-3.5, 3.5), rng_.uniform(-2.0, 2.0),
                                rng_.uniform(3.0, 9.0));
    truth_.setZero();
    truth_(L::kQ) = 1.0;
    truth_.segment<3>(L::kV) = Vec3<double>(0.25, 0.0, 0.15);
    truth_.segment<3>(L::kW) = Vec3<double>(0.0, 0.04, 0.0);
    frame_ = 0;
    return true;
  }

  double dt() const { return 1.0 / p_.fps; }
  int frame() const { return frame_; }
  int pointCount() const { return p_.points; }
  const MeasurementSimParams& params() const { return p_; }
  const Vec3<double>& point(int j) const { return points_[j]; }
  const CameraState<double>& truth() const { return truth_; }

  template <typename S>
  MotionNoise<S> motionNoise() const {
    MotionNoise<S> n;
    n.sigma_a = S(p_.sigma_a);
    n.sigma_alpha = S(p_.sigma_alpha);
    return n;
  }
  template <typename S>
  CameraModel<S> camera() const {
    CameraModel<S> cam;
    static_cast<void>(cam.init(castIntrinsics<S>(camera_.intrinsics())));  // valid, as camera_'s
    return cam;
  }

  /// Advance the truth one frame by Eq. 5 with impulses V = a dt,
  /// Omega = alpha dt drawn from the modelled noise.
  void step() {
    const double t = dt();
    CameraState<double> x = truth_;
    for (int i = 0; i < 3; ++i) {
      x(L::kV + i) += p_.sigma_a * t * rng_.normal();
      x(L::kW + i) += p_.sigma_alpha * t * rng_.normal();
    }
    truth_ = predictCameraState<double>(x, t, nullptr, nullptr);
    truth_.segment<4>(L::kQ).normalize();
    ++frame_;
  }

  /// The noisy pixel of point j seen from the true pose. False when the
  /// point is behind the camera or closer than margin_px to the border.
  bool observe(int j, double margin_px, Vec2<double>& z) {
    const Mat3<double> R_WC = rotationMatrix<double>(truth_.segment<4>(L::kQ));
    const Vec3<double> p_C = R_WC.transpose() * (points_[j] - truth_.segment<3>(L::kR));
    Vec2<double> uv;
    if (camera_.project(p_C, uv, nullptr) != Status::kOk) return false;
    if (!camera_.inImage(uv, margin_px)) return false;
    z = uv + Vec2<double>(p_.sigma_px * rng_.normal(), p_.sigma_px * rng_.normal());
    return true;
  }

  /// The filter's initial camera state — the truth plus a draw from the
  /// prior — and that prior P0. The orientation error is a rotation vector
  /// e ~ N(0, sigma_q0² I) applied on the right; P_qq is its image through
  /// q ⊗ q(e), plus a tiny multiple of q q^T so P0 is positive definite.
  template <typename S>
  void initialEstimate(CameraState<S>& xv, CameraCovariance<S>& P0) {
    CameraState<double> x = truth_;
    for (int i = 0; i < 3; ++i) {
      x(L::kR + i) += p_.sigma_r0 * rng_.normal();
      x(L::kV + i) += p_.sigma_v0 * rng_.normal();
      x(L::kW + i) += p_.sigma_w0 * rng_.normal();
    }
    const Vec3<double> e(p_.sigma_q0 * rng_.normal(), p_.sigma_q0 * rng_.normal(),
                         p_.sigma_q0 * rng_.normal());
    const Quat<double> q = quatMultiply<double>(truth_.segment<4>(L::kQ),
                                                quatFromRotationVector<double>(e, nullptr));
    x.segment<4>(L::kQ) = q;
    Mat<double, 4, 3> J_q_e = quatLeft<double>(q).rightCols<3>() * 0.5;
    CameraCovariance<double> P = CameraCovariance<double>::Zero();
    P.block<3, 3>(L::kR, L::kR) = Mat3<double>::Identity() * p_.sigma_r0 * p_.sigma_r0;
    P.block<4, 4>(L::kQ, L::kQ) =
        J_q_e * J_q_e.transpose() * (p_.sigma_q0 * p_.sigma_q0) +
        q * q.transpose() * (1e-6 * p_.sigma_q0 * p_.sigma_q0);
    P.block<3, 3>(L::kV, L::kV) = Mat3<double>::Identity() * p_.sigma_v0 * p_.sigma_v0;
    P.block<3, 3>(L::kW, L::kW) = Mat3<double>::Identity() * p_.sigma_w0 * p_.sigma_w0;
    xv = x.cast<S>();
    P0 = P.cast<S>();
  }

  /// Point j's prior for the filter: its inverse-depth coding anchored at the
  /// true initial camera centre (the origin), plus a draw from the diagonal
  /// prior returned in P_y. False for a degenerate coding.
  template <typename S>
  bool pointPrior(int j, Vec6<S>& y, Mat6<S>& P_y) {
    Vec6<double> yt;
    if (euclideanToInverseDepth<double>(Vec3<double>::Zero(), points_[j], yt, nullptr, nullptr) !=
        Status::kOk)
      return false;
    Vec6<double> sig;
    sig << p_.sigma_anchor, p_.sigma_anchor, p_.sigma_anchor, p_.sigma_angle, p_.sigma_angle,
        p_.sigma_rho_rel * yt(L::kRho);
    Vec6<double> ye = yt;
    for (int i = 0; i < 6; ++i) ye(i) += sig(i) * rng_.normal();
    y = ye.cast<S>();
    P_y = Mat6<double>(sig.cwiseAbs2().asDiagonal()).cast<S>();
    return true;
  }

 private:
  MeasurementSimParams p_{};
  Random rng_{0};
  CameraModel<double> camera_{};
  Vec3<double> points_[kMaxPoints] = {};
  CameraState<double> truth_ = CameraState<double>::Zero();
  int frame_ = 0;
};

}  // namespace didslam::sim
