// The metric start (SPEC §9): the initial camera covariance, the covariance
// a reset keeps, and reference points as features — the feature's Jacobian
// against central differences and its point against the reference point.
#include <didslam/inverse_depth.hpp>
#include <didslam/metric_start.hpp>
#include <didslam/rotation.hpp>
#include <doctest/doctest.h>

#include <Eigen/Dense>

#include "support/numeric_diff.hpp"

using namespace didslam;
using didslam::test::centralDifference;
using didslam::test::relativeError;

namespace {

using L = StateLayout;

Pose<double> tiltedPose() {
  Pose<double> p;
  p.r_WC = Vec3<double>(0.3, -0.2, -1.5);
  p.q_WC = quatFromRotationVector<double>(Vec3<double>(0.2, -0.1, 0.3), nullptr);
  return p;
}

bool symmetricPositiveDefinite(const CameraCovariance<double>& P) {
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-15) return false;
  Eigen::LLT<Eigen::Matrix<double, 13, 13>> llt(P);
  return llt.info() == Eigen::Success;
}

}  // namespace

TEST_CASE("the initial covariance: sigmas on r, v, w and a rotation error of sigma_q0 on q") {
  EngineParams<double> params;
  const Pose<double> pose = tiltedPose();
  const CameraCovariance<double> P0 = initialCameraCovariance(pose, params);
  CHECK(symmetricPositiveDefinite(P0));
  for (int i = 0; i < 3; ++i) {
    CHECK(P0(L::kR + i, L::kR + i) == doctest::Approx(params.sigma_r0 * params.sigma_r0));
    CHECK(P0(L::kV + i, L::kV + i) == doctest::Approx(params.sigma_v0 * params.sigma_v0));
    CHECK(P0(L::kW + i, L::kW + i) == doctest::Approx(params.sigma_w0 * params.sigma_w0));
  }
  // Mapped back to a rotation vector e (q = q0 ⊗ q(e), J = 2 [0 I] Left(q0)^T
  // at small e), the q block is sigma_q0² I per axis: checked by sampling the
  // map's linearisation independently of the code under test.
  const Mat<double, 3, 4> J_e_q =
      2.0 * quatLeft<double>(pose.q_WC).transpose().template bottomRows<3>();
  const Mat<double, 3, 3> P_e = J_e_q * P0.block<4, 4>(L::kQ, L::kQ) * J_e_q.transpose();
  const double s2 = params.sigma_q0 * params.sigma_q0;
  CHECK(relativeError(P_e, Mat<double, 3, 3>::Identity() * s2) < 1e-9);
  // No correlation between the blocks at the start.
  CHECK(P0.block<3, 10>(L::kR, L::kQ).cwiseAbs().maxCoeff() == 0.0);
  const CameraState<double> xv = cameraStateAtRest(pose);
  CHECK(xv.segment<3>(L::kR) == pose.r_WC);
  CHECK(xv.segment<4>(L::kQ) == pose.q_WC);
  CHECK(xv.segment<6>(L::kV).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("a reset keeps the pose covariance and restarts the velocities") {
  EngineParams<double> params;
  const Pose<double> pose = tiltedPose();
  Mat<double, 7, 7> A = Mat<double, 7, 7>::Random();
  const Mat<double, 7, 7> P_pose = A * A.transpose() * 1e-4;
  const CameraCovariance<double> P = resetCameraCovariance(pose.q_WC, P_pose, params);
  CHECK(P.block<3, 3>(L::kR, L::kR) == P_pose.topLeftCorner<3, 3>());
  CHECK(P.block<3, 4>(L::kR, L::kQ) == P_pose.block<3, 4>(0, 3));
  // Only the q q^T direction is added to the q block.
  const Mat<double, 4, 4> added = P.block<4, 4>(L::kQ, L::kQ) - P_pose.bottomRightCorner<4, 4>();
  const Vec4<double> q = pose.q_WC;
  CHECK(relativeError(added, q * q.transpose() * (1e-3 * params.sigma_q0 * params.sigma_q0)) <
        1e-12);
  for (int i = 0; i < 3; ++i) {
    CHECK(P(L::kV + i, L::kV + i) == doctest::Approx(params.sigma_v0 * params.sigma_v0));
    CHECK(P(L::kW + i, L::kW + i) == doctest::Approx(params.sigma_w0 * params.sigma_w0));
  }
  CHECK(P.block<7, 6>(L::kR, L::kV).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("a reference point becomes a feature through the camera centre") {
  const Vec3<double> r_WC(0.3, -0.2, -1.5);
  const Vec3<double> X_W(0.5, 0.4, 0.7);
  Vec6<double> y;
  Mat<double, 6, 13> J_y_xv;
  Mat6<double> P_extra;
  REQUIRE(referenceFeature(r_WC, X_W, 0.002, y, J_y_xv, P_extra) == Status::kOk);
  // The feature is the point: back to Euclidean it is X_W.
  Vec3<double> p;
  REQUIRE(inverseDepthToEuclidean<double>(y, p, nullptr) == Status::kOk);
  CHECK(relativeError(p, X_W) < 1e-12);
  CHECK(y.segment<3>(L::kAnchor) == r_WC);
  CHECK(y(L::kRho) == doctest::Approx(1.0 / (X_W - r_WC).norm()));
  // J_y_xv against central differences over the whole camera state (only r
  // enters: q, v, w have zero columns).
  CameraState<double> xv = CameraState<double>::Zero();
  xv.segment<3>(L::kR) = r_WC;
  xv(L::kQ) = 1.0;
  auto f = [&](const CameraState<double>& x) {
    Vec6<double> yy;
    Mat<double, 6, 13> J;
    Mat6<double> Pe;
    REQUIRE(referenceFeature(Vec3<double>(x.segment<3>(L::kR)), X_W, 0.002, yy, J, Pe) ==
            Status::kOk);
    return yy;
  };
  const Mat<double, 6, 13> J_num = centralDifference<6, 13>(f, xv, 1e-6);
  CHECK(relativeError(J_y_xv, J_num) < 1e-6);
  CHECK(J_y_xv.rightCols<10>().cwiseAbs().maxCoeff() == 0.0);
  // P_extra: symmetric, definite, and tiny on the anchor (it is the camera centre).
  CHECK((P_extra - P_extra.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(Eigen::LLT<Mat6<double>>(P_extra).info() == Eigen::Success);
  CHECK(P_extra(L::kAnchor, L::kAnchor) == doctest::Approx(0.002 * 0.002 * 1e-2));
  // A point at the camera centre has no ray.
  CHECK(referenceFeature(r_WC, r_WC, 0.002, y, J_y_xv, P_extra) == Status::kDegenerate);
}

TEST_CASE("the metric start's features are reference points, kept as the map's anchor") {
  // Four points 1 m in front of a camera at the origin looking along +Z,
  // their patches from a textured 64x64 image.
  static std::uint8_t pixels[64 * 64];
  for (int i = 0; i < 64 * 64; ++i) pixels[i] = static_cast<std::uint8_t>((i * 37 + (i / 64) * 11) & 0xff);
  const GreyImageView image{pixels, 64, 64, 64};
  Filter<ConfigD> filter;
  CameraState<double> xv = CameraState<double>::Zero();
  xv(L::kQ) = 1.0;
  REQUIRE(filter.reset(xv, CameraCovariance<double>::Identity() * 1e-4) == Status::kOk);
  FeatureMap<ConfigD> map;
  ReferencePoint<double> refs[4];
  const double u[4] = {16, 48, 48, 16}, v[4] = {16, 16, 48, 48};
  for (int k = 0; k < 4; ++k) {
    refs[k].X_W = Vec3<double>((u[k] - 32) / 50.0, (v[k] - 32) / 50.0, 1.0);
    refs[k].uv = Vec2<double>(u[k], v[k]);
  }
  REQUIRE(addReferenceFeatures(filter, map, refs, 4, image, 0.002) == Status::kOk);
  REQUIRE(filter.featureCount() == 4);
  for (int k = 0; k < 4; ++k) CHECK(map[k].reference);
}
