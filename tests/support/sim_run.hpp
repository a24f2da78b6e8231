// Runs the filter on the measurement-level simulation and scores it against
// the truth: the harness of the consistency, heap and determinism tests.
#pragma once

#include <didslam/filter.hpp>
#include <didslam/rotation.hpp>
#include <didslam/sim/measurement_sim.hpp>

#include <Eigen/Cholesky>

namespace didslam::test {

using Sim = sim::MeasurementSim<64>;

/// The pose error e = [r̂ - r, rotvec(q^* ⊗ q̂)] and its NEES e^T Σ^-1 e with
/// Σ the filter's pose covariance mapped into that error space.
template <typename F>
struct PoseScore {
  double position_error = 0;     ///< |r̂ - r|, m
  double orientation_error = 0;  ///< |rotvec|, rad
  double nees = 0;               ///< 6 degrees of freedom
};

template <typename F>
PoseScore<F> scorePose(const F& filter, const CameraState<double>& truth) {
  using L = StateLayout;
  const Eigen::Matrix<double, 7, 1> pose = filter.cameraState().template head<7>().template cast<double>();
  const Quat<double> q = truth.segment<4>(L::kQ);
  const Quat<double> q_conj(q(0), -q(1), -q(2), -q(3));
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = pose.head<3>() - truth.segment<3>(L::kR);
  const Quat<double> dq = quatMultiply<double>(q_conj, pose.segment<4>(L::kQ));
  e.tail<3>() = rotationVectorFromQuat<double>(dq);
  // d rotvec / d q̂ at small error: 2 [0 I] Left(q^*).
  Eigen::Matrix<double, 6, 7> T = Eigen::Matrix<double, 6, 7>::Zero();
  T.block<3, 3>(0, 0).setIdentity();
  T.block<3, 4>(3, 3) = 2.0 * quatLeft<double>(q_conj).bottomRows<3>();
  Eigen::Matrix<double, 7, 7> Ppose;
  const auto P = filter.P();
  for (int c = 0; c < 7; ++c)
    for (int r = 0; r < 7; ++r) Ppose(r, c) = double(P(r, c));
  const Eigen::Matrix<double, 6, 6> Sigma = T * Ppose * T.transpose();
  PoseScore<F> s;
  s.position_error = e.head<3>().norm();
  s.orientation_error = e.tail<3>().norm();
  s.nees = e.dot(Sigma.ldlt().solve(e));
  return s;
}

/// Sets up filter and simulation for one run: prior camera state and the
/// sim's points as features (their priors independent of the camera).
template <typename F>
Status startRun(F& filter, Sim& sim, const sim::MeasurementSimParams& params,
                unsigned long long seed) {
  using S = typename F::Scalar;
  if (!sim.init(params, seed)) return Status::kInvalidArgument;
  CameraState<S> xv;
  CameraCovariance<S> P0;
  sim.initialEstimate<S>(xv, P0);
  Status st = filter.reset(xv, P0);
  if (st != Status::kOk) return st;
  for (int j = 0; j < sim.pointCount(); ++j) {
    Vec6<S> y;
    Mat6<S> Py;
    if (!sim.pointPrior<S>(j, y, Py)) return Status::kDegenerate;
    st = filter.addFeature(y, Mat<S, 6, 13>::Zero(), Py, nullptr);
    if (st != Status::kOk) return st;
  }
  return Status::kOk;
}

/// One frame: advance the truth, predict, measure every visible feature,
/// batch-update with all of them. Storage for the measurements is the
/// caller's (no heap). filter_sigma_px > 0 tells the filter a pixel noise
/// other than the true one (to show an inconsistent filter is caught). Returns the number of measurements used (0 = none
/// visible, the frame is prediction only) or -1 on a filter error.
template <typename F>
int stepRun(F& filter, Sim& sim, const CameraModel<typename F::Scalar>& camera,
            Measurement<typename F::Scalar>* meas, double filter_sigma_px = 0) {
  using S = typename F::Scalar;
  const double kMarginPx = 5.0;
  sim.step();
  if (filter.predict(S(sim.dt()), sim.motionNoise<S>()) != Status::kOk) return -1;
  int m = 0;
  for (int i = 0; i < filter.featureCount() && m < F::kMaxMeasurements; ++i) {
    Measurement<S>& mi = meas[m];
    if (filter.predictMeasurement(i, camera, mi) != Status::kOk) continue;
    Vec2<double> z;
    if (!sim.observe(i, kMarginPx, z)) continue;
    mi.z = z.cast<S>();
    mi.sigma_px = Vec2<S>::Constant(
        S(filter_sigma_px > 0 ? filter_sigma_px : sim.params().sigma_px));
    ++m;
  }
  if (m == 0) return 0;
  if (filter.computeInnovation(meas, m) != Status::kOk) return -1;
  if (filter.update(nullptr) != Status::kOk) return -1;
  return m;
}

}  // namespace didslam::test
