// The filter's block-sparse prediction and batch update against a dense EKF
// written out in the test (an independent reference), feature add/remove,
// and every kind of bad input.
#include <didslam/delayed_init.hpp>
#include <didslam/filter.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/rotation.hpp>
#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "dense.hpp"
#include "support/sim_run.hpp"

using namespace didslam;
using namespace didslam::test;
using L = StateLayout;

namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

template <typename F>
MatX denseP(const F& f) {
  MatX P(f.dim(), f.dim());
  for (int c = 0; c < f.dim(); ++c)
    for (int r = 0; r < f.dim(); ++r) P(r, c) = double(f.P()(r, c));
  return P;
}
template <typename F>
VecX denseX(const F& f) {
  VecX x(f.dim());
  for (int i = 0; i < f.dim(); ++i) x(i) = double(f.x()[i]);
  return x;
}

/// A filter mid-run: the simulation started and run for `frames` frames.
template <typename F>
struct Running {
  std::unique_ptr<F> filter = std::make_unique<F>();
  std::unique_ptr<Sim> sim = std::make_unique<Sim>();
  std::vector<Measurement<typename F::Scalar>> meas =
      std::vector<Measurement<typename F::Scalar>>(F::kMaxMeasurements);
  CameraModel<typename F::Scalar> camera;
  explicit Running(int frames, int points = 24, unsigned long long seed = 7) {
    sim::MeasurementSimParams p;
    p.points = points;
    REQUIRE(startRun(*filter, *sim, p, seed) == Status::kOk);
    camera = sim->template camera<typename F::Scalar>();
    for (int k = 0; k < frames; ++k) REQUIRE(stepRun(*filter, *sim, camera, meas.data()) >= 0);
  }
  /// Measurements of every visible feature for the current truth.
  int measure() {
    int m = 0;
    for (int i = 0; i < filter->featureCount(); ++i) {
      Vec2<double> z;
      if (filter->predictMeasurement(i, camera, meas[m]) != Status::kOk) continue;
      if (!sim->observe(i, 5.0, z)) continue;
      meas[m].z = z.cast<typename F::Scalar>();
      ++m;
    }
    return m;
  }
};

bool bitwiseEqual(const double* a, const double* b, int n) {
  return std::memcmp(a, b, sizeof(double) * size_t(n)) == 0;
}

/// x and P copied out, to prove a failed call changed nothing.
template <typename F>
struct Snapshot {
  std::vector<double> x, P;
  int n = 0;
  explicit Snapshot(const F& f) : n(f.featureCount()) {
    for (int i = 0; i < f.dim(); ++i) x.push_back(double(f.x()[i]));
    for (int c = 0; c < f.dim(); ++c)
      for (int r = 0; r < f.dim(); ++r) P.push_back(double(f.P()(r, c)));
  }
  bool operator==(const Snapshot& o) const {
    return n == o.n && x.size() == o.x.size() && P.size() == o.P.size() &&
           bitwiseEqual(x.data(), o.x.data(), int(x.size())) &&
           bitwiseEqual(P.data(), o.P.data(), int(P.size()));
  }
};

/// P exactly symmetric and positive definite on the state's tangent space.
/// After renormalisation P has no variance along q̂ (J q̂ = 0: a unit
/// quaternion has no norm error), so the q block is mapped by the 3x4
/// tangent map 2 [0 I] Left(q̂^*) first; every other direction must carry
/// positive variance.
template <typename F>
bool symmetricPositiveDefinite(const F& f) {
  const MatX P = denseP(f);
  if ((P - P.transpose()).cwiseAbs().maxCoeff() != 0.0) return false;
  const int d = f.dim();
  const Quat<double> q = f.cameraState().template segment<4>(L::kQ).template cast<double>();
  const Quat<double> qc(q(0), -q(1), -q(2), -q(3));
  MatX T = MatX::Zero(d - 1, d);
  T.block(0, 0, 3, 3).setIdentity();
  T.block(3, 3, 3, 4) = 2.0 * quatLeft<double>(qc).bottomRows<3>();
  T.block(6, 7, d - 7, d - 7).setIdentity();
  const MatX Pt = T * P * T.transpose();
  // Along q̂ itself the variance is zero to rounding.
  const double along_q = q.dot(P.block<4, 4>(L::kQ, L::kQ) * q);
  if (std::fabs(along_q) > 1e-6 * P.block<4, 4>(L::kQ, L::kQ).trace()) return false;
  return Eigen::LLT<MatX>(Pt).info() == Eigen::Success;
}

}  // namespace

TEST_CASE("prediction equals the dense F P F^T + G Q G^T") {
  using F = Filter<ConfigD>;
  Running<F> run(5);
  F& f = *run.filter;
  const MatX P0 = denseP(f);
  const VecX x0 = denseX(f);
  const double dt = 1.0 / 15;
  const MotionNoise<double> noise = run.sim->motionNoise<double>();
  Mat<double, 13, 13> Fv;
  Mat<double, 13, 6> Gv;
  const CameraState<double> xv = predictCameraState<double>(x0.head<13>(), dt, &Fv, &Gv);
  MatX Ffull = MatX::Identity(f.dim(), f.dim());
  Ffull.topLeftCorner<13, 13>() = Fv;
  MatX Gfull = MatX::Zero(f.dim(), 6);
  Gfull.topRows<13>() = Gv;
  MatX Pref = Ffull * P0 * Ffull.transpose() + Gfull * impulseCovariance(noise, dt) * Gfull.transpose();
  VecX xref = x0;
  xref.head<13>() = xv;
  // The filter renormalises q with its Jacobian afterwards; so does the reference.
  Mat4<double> Jn;
  xref.segment<4>(L::kQ) = normalisedQuat<double>(xv.segment<4>(L::kQ), &Jn);
  MatX N = MatX::Identity(f.dim(), f.dim());
  N.block<4, 4>(L::kQ, L::kQ) = Jn;
  Pref = N * Pref * N.transpose();

  REQUIRE(f.predict(dt, noise) == Status::kOk);
  CHECK((denseX(f) - xref).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((denseP(f) - Pref).cwiseAbs().maxCoeff() < 1e-12 * Pref.cwiseAbs().maxCoeff());
  CHECK(symmetricPositiveDefinite(f));
  // P_yy is untouched bit for bit (Eq. 6: static features).
  const MatX P1 = denseP(f);
  CHECK((P1.bottomRightCorner(f.dim() - 13, f.dim() - 13) -
         P0.bottomRightCorner(f.dim() - 13, f.dim() - 13)).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("added motion noise equals a prediction with the impulses' variances summed") {
  // Independent impulses add their variances: predict(sigma_1) and then
  // addMotionNoise(sigma_2) is predict(sqrt(sigma_1^2 + sigma_2^2)), and
  // the state, P_vy and P_yy are what predict(sigma_1) left.
  using F = Filter<ConfigD>;
  Running<F> one(6), both(6);
  const double dt = 1.0 / 30;
  const MotionNoise<double> n1{2.0, 4.5}, n2{3.0, 8.0};
  const MotionNoise<double> sum{std::hypot(n1.sigma_a, n2.sigma_a),
                                std::hypot(n1.sigma_alpha, n2.sigma_alpha)};
  REQUIRE(one.filter->predict(dt, n1) == Status::kOk);
  const MatX P_before = denseP(*one.filter);
  const VecX x_before = denseX(*one.filter);
  REQUIRE(one.filter->addMotionNoise(dt, n2) == Status::kOk);
  REQUIRE(both.filter->predict(dt, sum) == Status::kOk);
  const MatX P1 = denseP(*one.filter), P2 = denseP(*both.filter);
  const int d = one.filter->dim();
  CHECK(bitwiseEqual(denseX(*one.filter).data(), x_before.data(), d));
  CHECK((P1 - P2).cwiseAbs().maxCoeff() < 1e-9 * P2.cwiseAbs().maxCoeff());
  // Outside the camera block nothing moved, bit for bit.
  MatX diff = P1 - P_before;
  diff.topLeftCorner<13, 13>().setZero();
  CHECK(diff.cwiseAbs().maxCoeff() == 0.0);
  CHECK(symmetricPositiveDefinite(*one.filter));
  // The widened block is larger along every impulse direction.
  CHECK((P1.topLeftCorner<13, 13>() - P_before.topLeftCorner<13, 13>()).diagonal().minCoeff() >= 0.0);
  CHECK(P1(L::kW, L::kW) > P_before(L::kW, L::kW));
  // Bad input changes nothing.
  const Snapshot<F> snap(*one.filter);
  CHECK(one.filter->addMotionNoise(0.0, n2) == Status::kInvalidArgument);
  CHECK(one.filter->addMotionNoise(dt, MotionNoise<double>{-1.0, 1.0}) ==
        Status::kInvalidArgument);
  CHECK(one.filter->addMotionNoise(std::numeric_limits<double>::quiet_NaN(), n2) ==
        Status::kInvalidArgument);
  CHECK(one.filter->addMotionNoise(dt, MotionNoise<double>{1.0, 1e300}) == Status::kNonFinite);
  CHECK(Snapshot<F>(*one.filter) == snap);
}

TEST_CASE("batch update equals the dense Kalman update with an explicit inverse") {
  using F = Filter<ConfigD>;
  Running<F> run(8);
  F& f = *run.filter;
  REQUIRE(f.predict(1.0 / 15, run.sim->motionNoise<double>()) == Status::kOk);
  run.sim->step();
  const int m = run.measure();
  REQUIRE(m >= 10);
  const MatX P = denseP(f);
  const VecX x = denseX(f);
  // Dense H (2m x dim), R, g.
  MatX H = MatX::Zero(2 * m, f.dim());
  MatX R = MatX::Zero(2 * m, 2 * m);
  VecX g(2 * m);
  for (int j = 0; j < m; ++j) {
    H.block<2, 7>(2 * j, 0) = run.meas[j].J.J_h_pose;
    H.block<2, 6>(2 * j, L::feature(run.meas[j].feature)) = run.meas[j].J.J_h_yi;
    R(2 * j, 2 * j) = R(2 * j + 1, 2 * j + 1) = 1.0;
    g.segment<2>(2 * j) = run.meas[j].z - run.meas[j].h;
  }
  const MatX S = H * P * H.transpose() + R;
  REQUIRE(f.computeInnovation(run.meas.data(), m) == Status::kOk);
  REQUIRE(f.innovationRows() == 2 * m);
  MatX Sf(2 * m, 2 * m);
  for (int c = 0; c < 2 * m; ++c)
    for (int r = 0; r < 2 * m; ++r) Sf(r, c) = f.innovationCovariance()(r, c);
  CHECK((Sf - S).cwiseAbs().maxCoeff() < 1e-9 * S.cwiseAbs().maxCoeff());
  for (int r = 0; r < 2 * m; ++r) CHECK(f.innovation()[r] == doctest::Approx(g(r)).epsilon(1e-12));
  // Each pair's own S_i (the active-search ellipse) is its diagonal block.
  for (int j = 0; j < m; ++j) {
    const Mat2<double> Si = f.measurementCovariance(run.meas[size_t(j)]);
    CHECK((Si - S.block<2, 2>(2 * j, 2 * j)).cwiseAbs().maxCoeff() < 1e-9 * S.cwiseAbs().maxCoeff());
  }
  CHECK((MatX(f.poseCovariance()) - P.topLeftCorner(7, 7)).cwiseAbs().maxCoeff() == 0.0);

  // Accept all but two pairs; the reference uses the accepted rows only.
  std::vector<std::uint8_t> accepted(size_t(m), 1);
  accepted[1] = accepted[size_t(m) - 2] = 0;
  std::vector<int> rows;
  for (int j = 0; j < m; ++j)
    if (accepted[size_t(j)]) rows.insert(rows.end(), {2 * j, 2 * j + 1});
  const int ka = int(rows.size());
  MatX HA(ka, f.dim());
  VecX gA(ka);
  MatX SA(ka, ka);
  for (int a = 0; a < ka; ++a) {
    HA.row(a) = H.row(rows[size_t(a)]);
    gA(a) = g(rows[size_t(a)]);
    for (int b = 0; b < ka; ++b) SA(a, b) = S(rows[size_t(a)], rows[size_t(b)]);
  }
  const MatX W = P * HA.transpose() * SA.inverse();  // Eq. 11
  VecX xref = x + W * gA;                             // Eq. 13
  MatX Pref = P - W * SA * W.transpose();             // Eq. 14
  Mat4<double> Jn;
  xref.segment<4>(L::kQ) = normalisedQuat<double>(Quat<double>(xref.segment<4>(L::kQ)), &Jn);
  MatX N = MatX::Identity(f.dim(), f.dim());
  N.block<4, 4>(L::kQ, L::kQ) = Jn;
  Pref = N * Pref * N.transpose();

  REQUIRE(f.update(accepted.data()) == Status::kOk);
  CHECK((denseX(f) - xref).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((denseP(f) - Pref).cwiseAbs().maxCoeff() < 1e-9 * P.cwiseAbs().maxCoeff());
  CHECK(symmetricPositiveDefinite(f));
  CHECK(std::fabs(f.cameraState().segment<4>(L::kQ).norm() - 1.0) < 1e-15);
  CHECK(f.innovationRows() == 0);  // consumed
  CHECK(f.update(nullptr) == Status::kInvalidArgument);
}

TEST_CASE_TEMPLATE("add and remove features mid-run keep P SPD and the others unchanged", Cfg,
                   ConfigF, ConfigD) {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  Running<F> run(10, 20);
  F& f = *run.filter;
  REQUIRE(f.featureCount() == 20);
  // Add a feature that depends on the camera (a DI-D-like promotion): the
  // cross-covariance is J P_v,: and the new block J P_vv J^T + P_extra.
  Mat<S, 6, 13> J = Mat<S, 6, 13>::Zero();
  J.template block<3, 3>(0, L::kR).setIdentity();  // anchor at the camera centre
  J(3, L::kQ + 2) = S(0.7);
  J(4, L::kQ + 1) = S(-0.4);
  J(5, L::kR + 2) = S(0.02);
  Mat6<S> P_extra = Mat6<S>::Identity() * S(1e-4);
  P_extra(5, 5) = S(1e-2);
  Vec6<S> y;
  y << S(0.1), S(0), S(0), S(0.2), S(-0.1), S(0.25);
  const MatX P_before = denseP(f);
  const VecX x_before = denseX(f);
  int slot = -1;
  REQUIRE(f.addFeature(y, J, P_extra, &slot) == Status::kOk);
  CHECK(slot == 20);
  CHECK(symmetricPositiveDefinite(f));
  const MatX P_after = denseP(f);
  const int d0 = int(P_before.rows());
  CHECK((P_after.topLeftCorner(d0, d0) - P_before).cwiseAbs().maxCoeff() == 0.0);
  const MatX Jd = J.template cast<double>();
  const MatX cross_ref = Jd * P_before.topRows(13);
  CHECK((P_after.block(d0, 0, 6, d0) - cross_ref).cwiseAbs().maxCoeff() <
        1e-5 * (1 + cross_ref.cwiseAbs().maxCoeff()));
  const MatX block_ref = Jd * P_before.topLeftCorner(13, 13) * Jd.transpose() +
                         MatX(P_extra.template cast<double>());
  CHECK((P_after.block(d0, d0, 6, 6) - block_ref).cwiseAbs().maxCoeff() < 1e-5);

  // Remove a feature from the middle: the others keep their values exactly.
  const VecX x_full = denseX(f);
  const MatX P_full = denseP(f);
  const int removed = 7;
  REQUIRE(f.removeFeature(removed) == Status::kOk);
  CHECK(f.featureCount() == 20);
  std::vector<int> keep;
  for (int i = 0; i < x_full.size(); ++i)
    if (i < L::feature(removed) || i >= L::feature(removed + 1)) keep.push_back(i);
  REQUIRE(int(keep.size()) == f.dim());
  const MatX P_now = denseP(f);
  const VecX x_now = denseX(f);
  bool same = true;
  for (size_t a = 0; a < keep.size(); ++a) {
    same = same && x_now(int(a)) == x_full(keep[a]);
    for (size_t b = 0; b < keep.size(); ++b) same = same && P_now(int(a), int(b)) == P_full(keep[a], keep[b]);
  }
  CHECK(same);
  CHECK(symmetricPositiveDefinite(f));
  // Remove the first and the last; keep running: the filter stays healthy.
  REQUIRE(f.removeFeature(0) == Status::kOk);
  REQUIRE(f.removeFeature(f.featureCount() - 1) == Status::kOk);
  CHECK(symmetricPositiveDefinite(f));
  static_cast<void>(x_before);
}

TEST_CASE_TEMPLATE("a feature from a source slot: J_u P_u,: against the dense product", Cfg,
                   ConfigF, ConfigD) {
  // y_new = g(x_v, y_source): the cross-covariance is [J, J_src] P_u,: and
  // the new block [J, J_src] P_uu [J, J_src]^T + P_extra, with u the camera
  // and the source's rows; the dense reference forms J_full (6 x dim) over
  // the whole state instead.
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  Running<F> run(10, 20);
  F& f = *run.filter;
  Mat<S, 6, 13> J = Mat<S, 6, 13>::Zero();
  J.template block<3, 3>(0, L::kR).setIdentity();
  J(3, L::kQ + 1) = S(0.3);
  J(5, L::kR + 2) = S(0.05);
  Mat6<S> J_src;
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) J_src(r, c) = S(0.1) * S(std::sin(1.0 + r + 7.0 * c));
  const Mat6<S> P_extra = Mat6<S>::Identity() * S(1e-4);
  Vec6<S> y;
  y << S(0.1), S(0.2), S(0), S(0.2), S(-0.1), S(0.4);
  const int source = 6;
  const MatX P_before = denseP(f);
  const int d0 = int(P_before.rows());
  int slot = -1;
  REQUIRE(f.addFeature(y, J, source, J_src, P_extra, &slot) == Status::kOk);
  CHECK(slot == 20);
  CHECK(symmetricPositiveDefinite(f));
  MatX J_full = MatX::Zero(6, d0);
  J_full.leftCols(13) = J.template cast<double>();
  J_full.block(0, L::feature(source), 6, 6) = J_src.template cast<double>();
  const MatX P_after = denseP(f);
  CHECK((P_after.topLeftCorner(d0, d0) - P_before).cwiseAbs().maxCoeff() == 0.0);
  const MatX cross_ref = J_full * P_before;
  const MatX block_ref =
      J_full * P_before * J_full.transpose() + MatX(P_extra.template cast<double>());
  const double tol = sizeof(S) == 4 ? 1e-5 : 1e-12;
  CHECK((P_after.block(d0, 0, 6, d0) - cross_ref).cwiseAbs().maxCoeff() <
        tol * (1 + cross_ref.cwiseAbs().maxCoeff()));
  CHECK((P_after.block(d0, d0, 6, 6) - block_ref).cwiseAbs().maxCoeff() <
        tol * (1 + block_ref.cwiseAbs().maxCoeff()));
  for (int r = 0; r < 6; ++r) CHECK(f.x()[L::feature(slot) + r] == y(r));
}

TEST_CASE("a point anchored on a clone of the pose says nothing of where the camera is") {
  // SPEC §7's stochastic clone, in the one case where the answer is known:
  // the camera clones its pose, a point is placed on its optical axis from
  // the clone (anchor = the clone's position, exactly), and the camera,
  // not having moved, sees the point where it predicts it. The match then
  // says nothing about where the camera is: its position covariance must
  // stay. The same point entered with pose 1's covariance as independent
  // noise (DI-D as the paper writes it) counts as an absolute reference and
  // shrinks it.
  using F = Filter<ConfigD>;
  double trace_after[2] = {0, 0}, trace_before = 0;
  for (int independent = 0; independent < 2; ++independent) {
    Running<F> run(10, 20);
    F& f = *run.filter;
    while (f.featureCount() > 0) REQUIRE(f.removeFeature(0) == Status::kOk);
    const Pose<double> pose = f.pose();
    trace_before = f.poseCovariance().topLeftCorner<3, 3>().trace();
    // The clone c = [δr, δθ] at zero: δr = r - r̂, δθ = 2 vec(q ⊗ q̂*).
    Mat<double, 6, 13> J_c = Mat<double, 6, 13>::Zero();
    J_c.block<3, 3>(0, L::kR).setIdentity();
    const Quat<double> q_conj(pose.q_WC(0), -pose.q_WC(1), -pose.q_WC(2), -pose.q_WC(3));
    J_c.block<3, 4>(3, L::kQ) = 2.0 * quatRight<double>(q_conj).bottomRows<3>();
    CHECK((poseCloneJacobian<double>(pose) - J_c).cwiseAbs().maxCoeff() == 0.0);  // the engine's
    const Mat6<double> floor = Mat6<double>::Identity() * 1e-12;
    int clone = -1;
    REQUIRE(f.addFeature(Vec6<double>::Zero(), J_c, floor, &clone) == Status::kOk);
    // The point 2 m along the optical axis: y = [r̂ + δr, angles of
    // exp(δθ) d, 1/2]; d(exp(δθ) d)/dδθ = -[d]x.
    const Vec3<double> d = rotationMatrix<double>(pose.q_WC).col(2);
    double theta = 0, phi = 0;
    Mat<double, 2, 3> J_ang;
    REQUIRE(rayAngles<double>(d, theta, phi, &J_ang) == Status::kOk);
    Vec6<double> y;
    y << pose.r_WC(0), pose.r_WC(1), pose.r_WC(2), theta, phi, 0.5;
    Mat3<double> d_cross;
    d_cross << 0, -d(2), d(1), d(2), 0, -d(0), -d(1), d(0), 0;
    Mat6<double> J_src = Mat6<double>::Zero();
    J_src.topLeftCorner<3, 3>().setIdentity();
    J_src.block<2, 3>(3, 3) = -J_ang * d_cross;
    Mat6<double> P_extra = Mat6<double>::Identity() * 1e-12;
    P_extra(5, 5) = 1e-4;
    if (independent) {
      // Pose 1's covariance (the clone's) as noise of its own, no clone.
      const MatX P = denseP(f);
      const Mat6<double> P_clone = P.block(L::feature(clone), L::feature(clone), 6, 6);
      P_extra += J_src * P_clone * J_src.transpose();
      // Exactly symmetric, as addFeature requires (a fused multiply-add, as
      // on aarch64, rounds the two triangles apart).
      P_extra = (0.5 * (P_extra + P_extra.transpose())).eval();
      REQUIRE(f.addFeature(y, Mat<double, 6, 13>::Zero(), P_extra, nullptr) == Status::kOk);
    } else {
      REQUIRE(f.addFeature(y, Mat<double, 6, 13>::Zero(), clone, J_src, P_extra, nullptr) ==
              Status::kOk);
    }
    Measurement<double> m;
    REQUIRE(f.predictMeasurement(f.featureCount() - 1, run.camera, m) == Status::kOk);
    m.z = m.h;  // seen where it is predicted: the camera did not move
    m.sigma_px = Vec2<double>::Constant(0.5);
    REQUIRE(f.computeInnovation(&m, 1) == Status::kOk);
    REQUIRE(f.update(nullptr) == Status::kOk);
    trace_after[independent] = f.poseCovariance().topLeftCorner<3, 3>().trace();
  }
  std::printf("camera position variance trace %.3e: after the match %.3e with the clone, %.3e "
              "with pose 1 independent\n",
              trace_before, trace_after[0], trace_after[1]);
  CHECK(trace_after[0] > 0.999 * trace_before);
  CHECK(trace_after[1] < 0.9 * trace_before);
}

TEST_CASE("bad input: a status, the filter unchanged and usable") {
  using F = Filter<ConfigD>;
  Running<F> run(6);
  F& f = *run.filter;
  REQUIRE(f.predict(1.0 / 15, run.sim->motionNoise<double>()) == Status::kOk);
  run.sim->step();
  const int m = run.measure();
  REQUIRE(m >= 5);
  const Snapshot<F> before(f);

  SUBCASE("NaN or Inf in a measurement") {
    std::vector<Measurement<double>> bad(run.meas.begin(), run.meas.begin() + m);
    bad[2].z(0) = std::nan("");
    CHECK(f.computeInnovation(bad.data(), m) == Status::kNonFinite);
    bad[2].z(0) = 100;
    bad[3].J.J_h_pose(1, 4) = INFINITY;
    CHECK(f.computeInnovation(bad.data(), m) == Status::kNonFinite);
    CHECK(Snapshot<F>(f) == before);
    CHECK(f.innovationRows() == 0);
  }
  SUBCASE("measurement of a slot that does not exist, repeated, or with zero noise") {
    std::vector<Measurement<double>> bad(run.meas.begin(), run.meas.begin() + m);
    bad[0].feature = f.featureCount();
    CHECK(f.computeInnovation(bad.data(), m) == Status::kInvalidArgument);
    bad[0].feature = bad[1].feature;
    CHECK(f.computeInnovation(bad.data(), m) == Status::kInvalidArgument);
    bad[0] = run.meas[0];
    bad[0].sigma_px(1) = 0;
    CHECK(f.computeInnovation(bad.data(), m) == Status::kInvalidArgument);
    CHECK(f.computeInnovation(bad.data(), 0) == Status::kInvalidArgument);
    CHECK(f.computeInnovation(nullptr, 1) == Status::kInvalidArgument);
    CHECK(Snapshot<F>(f) == before);
  }
  SUBCASE("a joint innovation covariance that is not positive definite") {
    // An overflowing H makes S non-finite: Cholesky refuses it and the
    // update is skipped.
    std::vector<Measurement<double>> bad(run.meas.begin(), run.meas.begin() + m);
    bad[1].J.J_h_yi *= 1e200;
    REQUIRE(f.computeInnovation(bad.data(), m) == Status::kOk);
    CHECK(f.update(nullptr) == Status::kNotPositiveDefinite);
    CHECK(Snapshot<F>(f) == before);
    // S_AA is factored in place in S: after a failed factorisation of a
    // subset (pairs 1, 2, 4, ...: compacted, so entries move) S is restored
    // bit for bit and the same update can be retried.
    REQUIRE(f.computeInnovation(bad.data(), m) == Status::kOk);
    const int k = f.innovationRows();
    std::vector<double> S_before;
    for (int c = 0; c < k; ++c)
      for (int r = 0; r < k; ++r) S_before.push_back(f.innovationCovariance()(r, c));
    std::vector<std::uint8_t> subset(size_t(m), 1);
    subset[0] = 0;
    subset[3] = 0;
    CHECK(f.update(subset.data()) == Status::kNotPositiveDefinite);
    CHECK(f.innovationRows() == k);
    std::vector<double> S_after;
    for (int c = 0; c < k; ++c)
      for (int r = 0; r < k; ++r) S_after.push_back(f.innovationCovariance()(r, c));
    CHECK(std::memcmp(S_before.data(), S_after.data(), sizeof(double) * S_before.size()) == 0);
    CHECK(f.update(subset.data()) == Status::kNotPositiveDefinite);
    CHECK(Snapshot<F>(f) == before);
    // The kernel itself refuses an indefinite matrix.
    double A[4] = {1, 2, 2, 1};
    CHECK(dense::choleskyInPlace(MatrixView<double>{A, 2, 2, 2}) == Status::kNotPositiveDefinite);
  }
  SUBCASE("nothing accepted") {
    REQUIRE(f.computeInnovation(run.meas.data(), m) == Status::kOk);
    std::vector<std::uint8_t> none(size_t(m), 0);
    CHECK(f.update(none.data()) == Status::kInvalidArgument);
    CHECK(Snapshot<F>(f) == before);
  }
  SUBCASE("a feature beyond capacity, or one that does not exist") {
    CHECK(f.removeFeature(-1) == Status::kNotFound);
    CHECK(f.removeFeature(f.featureCount()) == Status::kNotFound);
    Measurement<double> out;
    CHECK(f.predictMeasurement(f.featureCount(), run.camera, out) == Status::kNotFound);
    CHECK(Snapshot<F>(f) == before);
    const Mat6<double> Pe = Mat6<double>::Identity() * 1e-4;
    Vec6<double> y;
    y << 0, 0, 0, 0.1, 0.1, 0.2;
    while (f.featureCount() < F::kMaxFeatures)
      REQUIRE(f.addFeature(y, Mat<double, 6, 13>::Zero(), Pe, nullptr) == Status::kOk);
    const Snapshot<F> full(f);
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), Pe, nullptr) == Status::kCapacityExceeded);
    CHECK(Snapshot<F>(f) == full);
  }
  SUBCASE("bad new features: NaN, a non-SPD extra covariance") {
    Vec6<double> y;
    y << 0, 0, 0, 0.1, 0.1, std::nan("");
    const Mat6<double> Pe = Mat6<double>::Identity() * 1e-4;
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), Pe, nullptr) == Status::kNonFinite);
    y(5) = 0.2;
    Mat6<double> Pbad = Pe;
    Pbad(2, 2) = -1e-4;
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), Pbad, nullptr) == Status::kNotPositiveDefinite);
    Pbad = Pe;
    Pbad(0, 1) = 1e-5;  // not symmetric
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), Pbad, nullptr) == Status::kNotPositiveDefinite);
    // A source slot that is not a feature, a NaN in its Jacobian.
    const Mat6<double> J_src = Mat6<double>::Identity();
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), f.featureCount(), J_src, Pe, nullptr) ==
          Status::kNotFound);
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), -2, J_src, Pe, nullptr) == Status::kNotFound);
    Mat6<double> J_nan = J_src;
    J_nan(4, 1) = std::nan("");
    CHECK(f.addFeature(y, Mat<double, 6, 13>::Zero(), 0, J_nan, Pe, nullptr) == Status::kNonFinite);
    CHECK(Snapshot<F>(f) == before);
  }
  SUBCASE("bad prediction steps") {
    const MotionNoise<double> noise = run.sim->motionNoise<double>();
    CHECK(f.predict(0.0, noise) == Status::kInvalidArgument);
    CHECK(f.predict(-0.1, noise) == Status::kInvalidArgument);
    CHECK(f.predict(std::nan(""), noise) == Status::kInvalidArgument);
    MotionNoise<double> bad = noise;
    bad.sigma_a = std::nan("");
    CHECK(f.predict(0.1, bad) == Status::kInvalidArgument);
    CHECK(Snapshot<F>(f) == before);
  }
  SUBCASE("bad resets") {
    CameraState<double> xv = f.cameraState();
    CameraCovariance<double> P0 = CameraCovariance<double>::Identity() * 1e-4;
    xv(L::kQ) = 2;  // not a unit quaternion
    CHECK(f.reset(xv, P0) == Status::kInvalidArgument);
    xv = f.cameraState();
    xv(0) = INFINITY;
    CHECK(f.reset(xv, P0) == Status::kNonFinite);
    xv = f.cameraState();
    P0(3, 3) = -1;
    CHECK(f.reset(xv, P0) == Status::kNotPositiveDefinite);
    CHECK(Snapshot<F>(f) == before);
  }
  // Whatever was refused, the filter carries on.
  REQUIRE(f.predict(1.0 / 15, run.sim->motionNoise<double>()) == Status::kOk);
  run.sim->step();
  const int m2 = run.measure();
  REQUIRE(m2 > 0);
  REQUIRE(f.computeInnovation(run.meas.data(), m2) == Status::kOk);
  CHECK(f.update(nullptr) == Status::kOk);
  CHECK(symmetricPositiveDefinite(f));
}

TEST_CASE("an uninitialised filter refuses every call") {
  static Filter<ConfigF> f;
  CHECK(!f.initialised());
  CHECK(f.predict(0.1f, MotionNoise<float>{}) == Status::kInvalidArgument);
  CHECK(f.update(nullptr) == Status::kInvalidArgument);
  CHECK(f.removeFeature(0) == Status::kNotFound);
  CHECK(f.addFeature(Vec6<float>::Zero(), Mat<float, 6, 13>::Zero(), Mat6<float>::Identity(),
                     nullptr) == Status::kInvalidArgument);
}

TEST_CASE("the same input gives bit-identical output") {
  using F = Filter<ConfigF>;
  Running<F> a(40), b(40);
  REQUIRE(a.filter->dim() == b.filter->dim());
  CHECK(std::memcmp(a.filter->x(), b.filter->x(), sizeof(float) * size_t(a.filter->dim())) == 0);
  bool sameP = true;
  for (int c = 0; c < a.filter->dim(); ++c)
    for (int r = c; r < a.filter->dim(); ++r)
      sameP = sameP && std::memcmp(&a.filter->P()(r, c), &b.filter->P()(r, c), sizeof(float)) == 0;
  CHECK(sameP);
}

TEST_CASE_TEMPLATE("dense::allFinite is false exactly when one value is infinite or NaN", S, float,
                   double) {
  const S specials[] = {std::numeric_limits<S>::infinity(), -std::numeric_limits<S>::infinity(),
                        std::numeric_limits<S>::quiet_NaN(), -std::numeric_limits<S>::quiet_NaN()};
  const S finite[] = {S(0), -S(0), S(1), std::numeric_limits<S>::max(),
                      -std::numeric_limits<S>::max(), std::numeric_limits<S>::denorm_min(),
                      std::numeric_limits<S>::min()};
  S v[37];
  for (int i = 0; i < 37; ++i) v[i] = finite[i % 7];
  CHECK(dense::allFinite(v, 37));
  CHECK(dense::allFinite(v, 0));
  for (int at = 0; at < 37; ++at)
    for (const S bad : specials) {
      const S keep = v[at];
      v[at] = bad;
      CHECK_FALSE(dense::allFinite(v, 37));
      CHECK(dense::allFinite(v, at));  // the bad value just past the range
      v[at] = keep;
    }
}

TEST_CASE("borrowing the scratch drops a pending innovation; the filter is otherwise unchanged") {
  using F = Filter<ConfigD>;
  Running<F> run(6);
  F& f = *run.filter;
  REQUIRE(f.predict(1.0 / 15, run.sim->motionNoise<double>()) == Status::kOk);
  run.sim->step();
  const int m = run.measure();
  REQUIRE(m >= 1);
  REQUIRE(f.computeInnovation(run.meas.data(), m) == Status::kOk);
  const Snapshot<F> before(f);
  unsigned char* scratch = static_cast<unsigned char*>(f.borrowScratch());
  REQUIRE(scratch != nullptr);
  CHECK(reinterpret_cast<std::uintptr_t>(scratch) % 16 == 0);
  std::memset(scratch, 0xff, F::kScratchBytes);  // a borrower may write all of it
  CHECK(f.innovationRows() == 0);
  CHECK(f.update(nullptr) == Status::kInvalidArgument);
  CHECK(Snapshot<F>(f) == before);
  // The next innovation and update do not see what the borrower left: the
  // same run without the borrowing ends bit for bit the same.
  REQUIRE(f.computeInnovation(run.meas.data(), m) == Status::kOk);
  CHECK(f.update(nullptr) == Status::kOk);
  Running<F> ref(6);
  REQUIRE(ref.filter->predict(1.0 / 15, ref.sim->motionNoise<double>()) == Status::kOk);
  ref.sim->step();
  REQUIRE(ref.measure() == m);
  REQUIRE(ref.filter->computeInnovation(ref.meas.data(), m) == Status::kOk);
  REQUIRE(ref.filter->update(nullptr) == Status::kOk);
  CHECK(Snapshot<F>(f) == Snapshot<F>(*ref.filter));
}

TEST_CASE("lending the scratch's end during an innovation leaves the update the same bit for bit") {
  using F = Filter<ConfigD>;
  constexpr int kTotal = F::kMaxDim * F::kMaxRows;
  // One frame's update after a lend of `lent` scalars, written over with
  // NaN as a validator's matrix may be, and the accepted set `pattern`
  // (0: all; 1: every other pair; 2: the last pair only).
  const auto updated = [](int lent, int pattern, int* pairs) {
    auto run = std::make_unique<Running<F>>(6);
    F& f = *run->filter;
    REQUIRE(f.predict(1.0 / 15, run->sim->motionNoise<double>()) == Status::kOk);
    run->sim->step();
    const int m = run->measure();
    REQUIRE(m >= 4);
    *pairs = m;
    REQUIRE(f.computeInnovation(run->meas.data(), m) == Status::kOk);
    if (lent > 0) {
      double* lentPart = f.lendScratchDuringInnovation(lent);
      REQUIRE(lentPart != nullptr);
      std::memset(lentPart, 0xff, sizeof(double) * std::size_t(lent));
      CHECK(f.innovationRows() == 2 * m);  // the innovation stays
    }
    std::uint8_t accepted[F::kMaxMeasurements];
    for (int j = 0; j < m; ++j)
      accepted[j] = pattern == 0 ? 1 : pattern == 1 ? std::uint8_t(j % 2) : std::uint8_t(j == m - 1);
    REQUIRE(f.update(accepted) == Status::kOk);
    return std::make_unique<Snapshot<F>>(f);
  };
  int m = 0;
  for (int pattern = 0; pattern < 3; ++pattern) {
    const auto reference = updated(0, pattern, &m);
    // A validator's (2m)², a lend that reaches into the columns P H^T uses,
    // and the whole scratch.
    for (const int lent : {4 * m * m, kTotal - 2 * F::kMaxDim, kTotal}) {
      int pairs = 0;
      CHECK(*updated(lent, pattern, &pairs) == *reference);
      CHECK(pairs == m);
    }
  }
  // Nothing to lend without a pending innovation, or beyond the scratch.
  Running<F> run(2);
  CHECK(run.filter->lendScratchDuringInnovation(16) == nullptr);
  REQUIRE(run.filter->predict(1.0 / 15, run.sim->motionNoise<double>()) == Status::kOk);
  run.sim->step();
  const int k = run.measure();
  REQUIRE(run.filter->computeInnovation(run.meas.data(), k) == Status::kOk);
  CHECK(run.filter->lendScratchDuringInnovation(kTotal + 1) == nullptr);
  CHECK(run.filter->lendScratchDuringInnovation(-1) == nullptr);
  CHECK(run.filter->lendScratchDuringInnovation(kTotal) != nullptr);
}

TEST_CASE_TEMPLATE("dense::solveLowerInPlace and solveLowerTransposeInPlace solve L x = b and "
                   "L^T x = b as Eigen's triangular solves",
                   S, float, double) {
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  std::mt19937_64 bits(42);
  auto uniform = [&bits](double lo, double hi) {
    return lo + (hi - lo) * double(bits() >> 11) * (1.0 / 9007199254740992.0);
  };
  const S tol = sizeof(S) == 8 ? S(1e-12) : S(2e-5);
  for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 13, 31, 64}) {  // every remainder of the 4-way sums
    Mat Lm = Mat::Zero(n, n);
    for (int c = 0; c < n; ++c) {
      Lm(c, c) = S(uniform(1.0, 2.0));
      for (int r = c + 1; r < n; ++r) Lm(r, c) = S(uniform(-0.5, 0.5) / n);
    }
    Vec b(n);
    for (int i = 0; i < n; ++i) b(i) = S(uniform(-1.0, 1.0));
    const ConstMatrixView<S> view(Lm.data(), n, n, n);
    Vec x = b;
    dense::solveLowerInPlace(view, x.data());
    const Vec xRef = Lm.template triangularView<Eigen::Lower>().solve(b);
    CHECK((x - xRef).cwiseAbs().maxCoeff() <= tol * (S(1) + xRef.cwiseAbs().maxCoeff()));
    Vec y = b;
    dense::solveLowerTransposeInPlace(view, y.data());
    const Vec yRef = Lm.transpose().template triangularView<Eigen::Upper>().solve(b);
    CHECK((y - yRef).cwiseAbs().maxCoeff() <= tol * (S(1) + yRef.cwiseAbs().maxCoeff()));
    CHECK(((Lm.transpose() * y) - b).cwiseAbs().maxCoeff() <= S(10) * tol);
  }
}
