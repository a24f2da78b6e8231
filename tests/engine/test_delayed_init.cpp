// DI-D (SPEC §7): parallax geometry, the promotion Jacobians against central
// differences, and a Monte-Carlo check that the promoted feature's covariance
// matches the sampled spread of the initialisation function.
#include <didslam/delayed_init.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/rotation.hpp>
#include <didslam/sim/random.hpp>
#include <didslam/state_layout.hpp>
#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>

#include "support/numeric_diff.hpp"

using namespace didslam;
using didslam::test::centralDifference;
using didslam::test::relativeError;

namespace {

template <typename S>
CameraModel<S> camera() {
  CameraIntrinsics<S> k;
  k.width = 424;
  k.height = 240;
  k.fx = k.fy = S(220);
  k.cx = S(211.5);
  k.cy = S(119.5);
  k.k1 = S(-0.12);
  k.k2 = S(0.02);
  CameraModel<S> cam;
  REQUIRE(cam.init(k) == Status::kOk);
  return cam;
}

/// Two poses and a point seen from both; the pixels are exact.
template <typename S>
struct Scene {
  Pose<S> pose1, pose2;
  Vec2<S> uv1, uv2;
  Vec3<double> point;
};

template <typename S>
bool makeScene(sim::Random& rng, const CameraModel<S>& cam, double baseline, Scene<S>& sc) {
  Pose<double> p1, p2;
  p1.r_WC = Vec3<double>(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  p1.q_WC = quatFromRotationVector<double>(
      Vec3<double>(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)), nullptr);
  const Vec3<double> dir(rng.uniform(-1, 1), rng.uniform(-0.3, 0.3), rng.uniform(-1, 1));
  p2.r_WC = p1.r_WC + baseline * dir.normalized();
  p2.q_WC = quatMultiply<double>(
      p1.q_WC, quatFromRotationVector<double>(
                   Vec3<double>(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)),
                   nullptr));
  // A point in front of camera 1, 1 to 4 m away, seen by both.
  const double depth = rng.uniform(1.0, 4.0);
  const Vec3<double> p_C1(rng.uniform(-0.5, 0.5) * depth, rng.uniform(-0.3, 0.3) * depth, depth);
  sc.point = rotationMatrix<double>(p1.q_WC) * p_C1 + p1.r_WC;
  const CameraModel<double> camd = [&] {
    CameraIntrinsics<double> k;
    const auto& ks = cam.intrinsics();
    k.width = ks.width; k.height = ks.height;
    k.fx = double(ks.fx); k.fy = double(ks.fy); k.cx = double(ks.cx); k.cy = double(ks.cy);
    k.k1 = double(ks.k1); k.k2 = double(ks.k2);
    CameraModel<double> c;
    static_cast<void>(c.init(k));
    return c;
  }();
  Vec2<double> uv1, uv2;
  const Vec3<double> p_C2 = rotationMatrix<double>(p2.q_WC).transpose() * (sc.point - p2.r_WC);
  if (camd.project(p_C1, uv1, nullptr) != Status::kOk || !camd.inImage(uv1, 6)) return false;
  if (camd.project(p_C2, uv2, nullptr) != Status::kOk || !camd.inImage(uv2, 6)) return false;
  sc.pose1.r_WC = p1.r_WC.cast<S>();
  sc.pose1.q_WC = p1.q_WC.cast<S>();
  sc.pose2.r_WC = p2.r_WC.cast<S>();
  sc.pose2.q_WC = p2.q_WC.cast<S>();
  sc.uv1 = uv1.cast<S>();
  sc.uv2 = uv2.cast<S>();
  return true;
}

/// The first random scene with the given baseline whose candidate promotes
/// with a parallax of at least min_alpha rad.
void promotedScene(sim::Random& rng, const CameraModel<double>& cam, double baseline_m,
                   double min_alpha, Scene<double>& sc, Promotion<double>& pr) {
  while (!makeScene(rng, cam, baseline_m, sc) ||
         promoteCandidate<double>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk ||
         pr.parallax.alpha < min_alpha) {
  }
}

}  // namespace

TEST_CASE_TEMPLATE("the promoted feature is the triangulated point", S, float, double) {
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(11);
  int tested = 0;
  for (int i = 0; i < 500 && tested < 200; ++i) {
    Scene<S> sc;
    if (!makeScene(rng, cam, rng.uniform(0.05, 0.6), sc)) continue;
    Promotion<S> pr;
    if (promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk) continue;
    ++tested;
    Vec3<S> p;
    REQUIRE(inverseDepthToEuclidean<S>(pr.y, p, nullptr) == Status::kOk);
    // Exact pixels: the point comes back up to the unprojection tolerance,
    // which the sine rule amplifies by depth / baseline.
    const double depth = (sc.point - sc.pose1.r_WC.template cast<double>()).norm();
    const double tol = (sizeof(S) == 4 ? 2e-4 : 1e-7) * depth * depth / double(pr.parallax.baseline_m);
    CHECK((p.template cast<double>() - sc.point).norm() < tol + (sizeof(S) == 4 ? 1e-4 : 1e-9));
    CHECK(pr.parallax.alpha > S(0));
    CHECK(std::fabs(double(pr.parallax.alpha + pr.parallax.beta + pr.parallax.gamma) - M_PI) < 1e-5);
    Parallax<S> px;
    REQUIRE(computeParallax<S>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, px) == Status::kOk);
    CHECK(std::fabs(double(px.alpha - pr.parallax.alpha)) < 1e-4);
  }
  CHECK(tested >= 150);
  // No baseline, NaN: statuses.
  Scene<S> sc;
  while (!makeScene(rng, cam, 0.3, sc)) {
  }
  Promotion<S> pr;
  CHECK(promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose1, sc.uv1, pr) == Status::kDegenerate);
  Vec2<S> bad = sc.uv2;
  bad(0) = S(NAN);
  CHECK(promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, bad, pr) == Status::kNonFinite);
}

TEST_CASE_TEMPLATE("promotion Jacobians against central differences", S, float, double) {
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(12);
  int tested = 0;
  for (int i = 0; i < 400 && tested < 100; ++i) {
    Scene<S> sc;
    if (!makeScene(rng, cam, rng.uniform(0.1, 0.6), sc)) continue;
    Promotion<S> pr;
    if (promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk) continue;
    ++tested;
    // Current camera state x_v = [r_WC, q_WC, v_W, w_C].
    Mat<S, 13, 1> xv = Mat<S, 13, 1>::Zero();
    xv.template head<3>() = sc.pose2.r_WC;
    xv.template segment<4>(3) = sc.pose2.q_WC;
    auto fx = [&](const Mat<S, 13, 1>& x) {
      Pose<S> p2;
      p2.r_WC = x.template head<3>();
      p2.q_WC = x.template segment<4>(3);
      Promotion<S> o;
      REQUIRE(promoteCandidate<S>(cam, sc.pose1, sc.uv1, p2, sc.uv2, o) == Status::kOk);
      return o.y;
    };
    Mat<S, 11, 1> lam;
    lam << sc.pose1.r_WC, sc.pose1.q_WC, sc.uv1, sc.uv2;
    auto fl = [&](const Mat<S, 11, 1>& l) {
      Pose<S> p1;
      p1.r_WC = l.template head<3>();
      p1.q_WC = l.template segment<4>(3);
      Promotion<S> o;
      REQUIRE(promoteCandidate<S>(cam, p1, Vec2<S>(l.template segment<2>(7)), sc.pose2,
                                  Vec2<S>(l.template segment<2>(9)), o) == Status::kOk);
      return o.y;
    };
    const S h = didslam::test::DiffTolerance<S>::kStep;
    const S tol = (sizeof(S) == 4 ? S(2e-2) : S(1e-5));
    CHECK(relativeError(pr.J_y_xv, centralDifference<6, 13>(fx, xv, h)) < tol);
    // Pixel inputs are O(100): the step scales with them.
    CHECK(relativeError(pr.J_y_lambda, centralDifference<6, 11>(fl, lam, h)) < tol);
  }
  CHECK(tested >= 80);
}

TEST_CASE_TEMPLATE("a pose clone: its birth Jacobian undoes a small error, the promotion's Jacobian in it against central differences", S, float, double) {
  // SPEC §7's stochastic clone c = [δr, δθ] of pose 1 (beyond the paper).
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(14);
  int tested = 0;
  for (int i = 0; i < 400 && tested < 60; ++i) {
    Scene<S> sc;
    if (!makeScene(rng, cam, rng.uniform(0.1, 0.6), sc)) continue;
    // Birth: a camera state a small error away from pose 1 maps through
    // poseCloneJacobian to the c whose clonedPose is that state's pose.
    const Vec3<double> e_r(rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3),
                           rng.uniform(-1e-3, 1e-3));
    const Vec3<double> e_q(rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3),
                           rng.uniform(-1e-3, 1e-3));
    const Pose<double> p1{sc.pose1.r_WC.template cast<double>(),
                          sc.pose1.q_WC.template cast<double>()};
    Pose<double> truth;
    truth.r_WC = p1.r_WC + e_r;
    truth.q_WC = quatMultiply<double>(quatFromRotationVector<double>(e_q, nullptr), p1.q_WC);
    Mat<double, 13, 1> dx = Mat<double, 13, 1>::Zero();
    dx.head<3>() = truth.r_WC - p1.r_WC;
    dx.segment<4>(3) = truth.q_WC - p1.q_WC;
    const Vec6<double> c = poseCloneJacobian<double>(p1) * dx;
    const Pose<double> back = clonedPose<double>(p1, c, nullptr);
    CHECK((back.r_WC - truth.r_WC).norm() < 1e-12);
    CHECK((back.q_WC - truth.q_WC).norm() < 1e-5);  // second order in 1e-3 rad
    // The promotion as a function of the clone: y(clonedPose(pose 1, c)).
    Vec6<S> c0;
    c0 << S(2e-3), S(-1e-3), S(4e-3), S(3e-3), S(-2e-3), S(1e-3);  // a clone the filter moved
    Mat<S, 4, 3> J_q1;
    const Pose<S> pose1 = clonedPose<S>(sc.pose1, c0, &J_q1);
    Promotion<S> pr;
    if (promoteCandidate<S>(cam, pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk) continue;
    ++tested;
    auto fc = [&](const Vec6<S>& cc) {
      Promotion<S> o;
      REQUIRE(promoteCandidate<S>(cam, clonedPose<S>(sc.pose1, cc, nullptr), sc.uv1, sc.pose2,
                                  sc.uv2, o) == Status::kOk);
      return o.y;
    };
    // In float the 2e-3 rad step's truncation in the inverse depth's rows
    // reaches 4e-2 (the double case is the tight one).
    const S h = didslam::test::DiffTolerance<S>::kStep;
    const S tol = (sizeof(S) == 4 ? S(6e-2) : S(1e-5));
    CHECK(relativeError(promotionCloneJacobian<S>(pr, J_q1), centralDifference<6, 6>(fc, c0, h)) <
          tol);
  }
  CHECK(tested >= 50);
}

TEST_CASE("Monte-Carlo: the promoted covariance matches the sampled spread") {
  using S = double;
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(13);
  Scene<S> sc;
  Promotion<S> pr;
  promotedScene(rng, cam, 0.25, 0.0, sc, pr);
  // Input uncertainty: positions 3 mm, orientation errors 2 mrad per axis
  // (a rotation vector applied on the right, so the 4x4 quaternion covariance
  // is its image, rank 3), pixels 1 px. Pose 1 (stored with the candidate)
  // and the current pose are independent, as SPEC §7 treats them.
  const double sr = 3e-3, sq = 2e-3, spx = 1.0;
  auto poseCov = [&](const Quat<double>& q) {
    Mat<double, 7, 7> P = Mat<double, 7, 7>::Zero();
    P.block<3, 3>(0, 0) = Mat3<double>::Identity() * sr * sr;
    const Mat<double, 4, 3> J = quatLeft<double>(q).rightCols<3>() * 0.5;
    P.block<4, 4>(3, 3) = J * J.transpose() * sq * sq;
    return P;
  };
  const Mat<double, 7, 7> P1 = poseCov(sc.pose1.q_WC), P2 = poseCov(sc.pose2.q_WC);
  const Mat6<double> predicted =
      promotionInputCovariance<double>(pr.J_y_lambda, P1, spx) +
      pr.J_y_xv.leftCols<7>() * P2 * pr.J_y_xv.leftCols<7>().transpose();

  const int kSamples = 20000;
  Vec6<double> mean = Vec6<double>::Zero();
  Mat6<double> second = Mat6<double>::Zero();
  int used = 0;
  auto perturb = [&](const Pose<double>& p) {
    Pose<double> o;
    o.r_WC = p.r_WC + sr * Vec3<double>(rng.normal(), rng.normal(), rng.normal());
    o.q_WC = quatMultiply<double>(
        p.q_WC, quatFromRotationVector<double>(
                    sq * Vec3<double>(rng.normal(), rng.normal(), rng.normal()), nullptr));
    return o;
  };
  for (int i = 0; i < kSamples; ++i) {
    const Pose<double> p1 = perturb(sc.pose1), p2 = perturb(sc.pose2);
    const Vec2<double> uv1 = sc.uv1 + spx * Vec2<double>(rng.normal(), rng.normal());
    const Vec2<double> uv2 = sc.uv2 + spx * Vec2<double>(rng.normal(), rng.normal());
    Promotion<double> o;
    if (promoteCandidate<double>(cam, p1, uv1, p2, uv2, o) != Status::kOk) continue;
    const Vec6<double> d = o.y - pr.y;
    mean += d;
    second += d * d.transpose();
    ++used;
  }
  REQUIRE(used > kSamples * 99 / 100);
  mean /= used;
  const Mat6<double> sampled = second / used - mean * mean.transpose();
  // Compare as correlation-normalised differences: (C_s - C_p)_ij /
  // sqrt(C_p,ii C_p,jj). Sampling error alone is ~1/sqrt(N) = 0.007.
  double worst = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      worst = std::max(worst, std::fabs(sampled(i, j) - predicted(i, j)) /
                                  std::sqrt(predicted(i, i) * predicted(j, j)));
  std::printf("DI-D Monte-Carlo (%d samples, baseline %.3f m, parallax %.2f deg, depth %.2f m): "
              "sigma_rho predicted %.4g sampled %.4g 1/m; worst normalised covariance error %.4f\n",
              used, pr.parallax.baseline_m, pr.parallax.alpha * 57.29578,
              1.0 / pr.y(5), std::sqrt(predicted(5, 5)), std::sqrt(sampled(5, 5)), worst);
  CHECK(worst < 0.05);
  for (int i = 0; i < 6; ++i)
    CHECK(sampled(i, i) == doctest::Approx(predicted(i, i)).epsilon(0.08));
  // The same comparison with the current-pose term left out must fail: the
  // check can tell a wrong covariance from a right one.
  const Mat6<double> incomplete = promotionInputCovariance<double>(pr.J_y_lambda, P1, spx);
  CHECK(std::fabs(sampled(5, 5) - incomplete(5, 5)) / predicted(5, 5) > 0.08);
  // The variance the promotion test reads (measuredInverseDepthVariance)
  // is the sampled spread of rho, with both poses' terms.
  const double var_rho = measuredInverseDepthVariance<double>(P2, pr, incomplete);
  CHECK(var_rho == doctest::Approx(predicted(5, 5)).epsilon(1e-12));
  CHECK(var_rho == doctest::Approx(sampled(5, 5)).epsilon(0.08));
  CHECK(std::fabs(var_rho - incomplete(5, 5)) / var_rho > 0.08);
}

TEST_CASE("at a fixed angle, the measured inverse depth's sigma grows with the poses' uncertainty") {
  // The promotion test (EngineParams::promotion_sigma_ratio) must turn away
  // a triangle whose angle passes alpha_min when the poses it was measured
  // from are uncertain, and pass the same triangle from well-known poses.
  using S = double;
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(17);
  Scene<S> sc;
  Promotion<S> pr;
  promotedScene(rng, cam, 0.3, 0.14, sc, pr);
  auto sigmaRho = [&](double sr, double sq) {
    Mat<S, 7, 7> P = Mat<S, 7, 7>::Zero();
    P.block<3, 3>(0, 0) = Mat3<S>::Identity() * sr * sr;
    P.block<4, 4>(3, 3) = Mat4<S>::Identity() * sq * sq * 0.25;
    const Mat6<S> P_extra = promotionInputCovariance<S>(pr.J_y_lambda, P, 1.0);
    return std::sqrt(measuredInverseDepthVariance<S>(P, pr, P_extra)) / pr.y(5);
  };
  const double well = sigmaRho(5e-4, 5e-4), unsure = sigmaRho(2e-2, 2e-2);
  const double ratio = 0.05;  // docs/results.md, "A depth the parallax measured"
  std::printf("parallax %.2f deg, baseline %.3f m: sigma_rho / rho %.4f from 0.5 mm / 0.5 mrad "
              "poses, %.4f from 2 cm / 20 mrad (the test: %.2f)\n",
              pr.parallax.alpha * 57.29578, pr.parallax.baseline_m, well, unsure, ratio);
  CHECK(well < ratio);
  CHECK(unsure > ratio);
  CHECK(unsure > 5 * well);
}

TEST_CASE_TEMPLATE("promotion on the ray: the ray's angles, the prior's depth, Jacobians against central differences", S, float, double) {
  const CameraModel<S> cam = camera<S>();
  sim::Random rng(13);
  int tested = 0;
  for (int i = 0; i < 200 && tested < 50; ++i) {
    Scene<S> sc;
    if (!makeScene(rng, cam, 0.2, sc)) continue;
    Promotion<S> pr;
    const S rho_prior = S(0.4);
    REQUIRE(promoteOnRay<S>(cam, sc.pose1, sc.uv1, rho_prior, pr) == Status::kOk);
    ++tested;
    // The feature lies on the ray through uv1 at 1/rho_prior.
    Vec3<S> p;
    REQUIRE(inverseDepthToEuclidean<S>(pr.y, p, nullptr) == Status::kOk);
    const Vec3<double> to_point = sc.point - sc.pose1.r_WC.template cast<double>();
    const Vec3<double> to_feature = (p - sc.pose1.r_WC).template cast<double>();
    CHECK(to_feature.normalized().dot(to_point.normalized()) > 1 - 1e-5);
    CHECK(std::fabs(to_feature.norm() - 1 / double(rho_prior)) < 1e-3);
    CHECK(pr.y(StateLayout::kRho) == rho_prior);
    CHECK(pr.J_y_xv.isZero());  // nothing of the current camera enters
    Mat<S, 11, 1> lam;
    lam << sc.pose1.r_WC, sc.pose1.q_WC, sc.uv1, sc.uv2;
    auto fl = [&](const Mat<S, 11, 1>& l) {
      Pose<S> p1;
      p1.r_WC = l.template head<3>();
      p1.q_WC = l.template segment<4>(3);
      Promotion<S> o;
      REQUIRE(promoteOnRay<S>(cam, p1, Vec2<S>(l.template segment<2>(7)), rho_prior, o) ==
              Status::kOk);
      return o.y;
    };
    const S h = didslam::test::DiffTolerance<S>::kStep;
    const S tol = (sizeof(S) == 4 ? S(2e-2) : S(1e-5));
    CHECK(relativeError(pr.J_y_lambda, centralDifference<6, 11>(fl, lam, h)) < tol);
  }
  CHECK(tested >= 40);
}

TEST_CASE("the inverse-depth prior: fused by weight, a measured depth kept, an unmeasured one replaced") {
  // rho = w rho_D + (1 - w) rho_prior with w = s_p² / (s_D² + s_p²): check
  // the weight, the mean, the scaled Jacobian rows and the fused variance
  // against the textbook product of two Gaussians.
  const CameraModel<double> cam = camera<double>();
  sim::Random rng(14);
  const Mat<double, 7, 7> P_pose = Mat<double, 7, 7>::Identity() * 1e-6;
  const Mat<double, 7, 7> P1 = Mat<double, 7, 7>::Identity() * 1e-6;
  int tested = 0;
  for (int i = 0; i < 200 && tested < 20; ++i) {
    Scene<double> sc;
    if (!makeScene(rng, cam, rng.uniform(0.02, 0.6), sc)) continue;
    Promotion<double> pr;
    if (promoteCandidate<double>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk) continue;
    ++tested;
    const Mat6<double> P_extra0 = promotionInputCovariance<double>(pr.J_y_lambda, P1, 1.0);
    const int k = StateLayout::kRho;
    const Mat<double, 1, 7> J = pr.J_y_xv.block<1, 7>(k, 0);
    const double var_D = (J * P_pose * J.transpose())(0, 0) + P_extra0(k, k);
    const double rho_D = pr.y(k);
    for (double sigma_prior : {1e-3, 0.3, 30.0}) {
      Promotion<double> f = pr;
      Mat6<double> P_extra = P_extra0;
      const double rho_prior = 0.5;
      const double w = fuseInverseDepthPrior<double>(P_pose, rho_prior, sigma_prior, f, P_extra);
      const double var_p = sigma_prior * sigma_prior;
      CHECK(w == doctest::Approx(var_p / (var_D + var_p)));
      CHECK(f.y(k) == doctest::Approx((rho_D / var_D + rho_prior / var_p) / (1 / var_D + 1 / var_p)));
      const Mat<double, 1, 7> Jf = f.J_y_xv.block<1, 7>(k, 0);
      const double var_fused = (Jf * P_pose * Jf.transpose())(0, 0) + P_extra(k, k);
      CHECK(var_fused == doctest::Approx(1 / (1 / var_D + 1 / var_p)).epsilon(1e-9));
      CHECK((f.J_y_lambda.row(k) - w * pr.J_y_lambda.row(k)).norm() < 1e-12);
      CHECK((f.y.head<5>() - pr.y.head<5>()).norm() == 0.0);
      if (sigma_prior > 10) CHECK(std::fabs(f.y(k) - rho_D) < 1e-3 * std::fabs(rho_D) + 1e-6);
      if (sigma_prior < 1e-2 && var_D > 1e-4) CHECK(std::fabs(f.y(k) - rho_prior) < 0.05);
    }
  }
  CHECK(tested >= 15);
}

TEST_CASE_TEMPLATE("the track's third view: a static point fits, a slide does not", S, float, double) {
  const CameraModel<S> cam = camera<S>();
  const double f = double(cam.intrinsics().fx);
  sim::Random rng(29);
  int tested = 0, slid = 0;
  auto angle = [](const Vec3<double>& a, const Vec3<double>& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
  };
  for (int i = 0; i < 1000 && tested < 150; ++i) {
    Scene<S> sc;
    if (!makeScene(rng, cam, rng.uniform(0.1, 0.6), sc)) continue;
    // The middle view: halfway along the baseline; it saw the track on the
    // ray to the point.
    const Vec3<double> c1 = sc.pose1.r_WC.template cast<double>();
    const Vec3<double> c_mid = 0.5 * (c1 + sc.pose2.r_WC.template cast<double>());
    const Vec3<double> d_mid = (sc.point - c_mid).normalized();
    // A static point: its two ends triangulate it, and it lies on that ray.
    Promotion<S> pr;
    if (promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) != Status::kOk) continue;
    S px = S(-1);
    REQUIRE(trackResidual<S>(cam, pr.y, c_mid.cast<S>(), d_mid.cast<S>(), px) == Status::kOk);
    CHECK(double(px) < (sizeof(S) == 4 ? 0.05 : 1e-5));
    ++tested;
    // A slide: at the last frame the track sits where a point at 60 % of the
    // depth along ray 1 would be, so two views take it for that point. The
    // residual is the angle at the middle view between the two points, in
    // pixels of the focal length, computed here from the points themselves.
    const Vec3<double> near = c1 + 0.6 * (sc.point - c1);
    const Vec3<double> p_C2 =
        rotationMatrix<double>(sc.pose2.q_WC.template cast<double>()).transpose() *
        (near - sc.pose2.r_WC.template cast<double>());
    Vec2<S> uv2_slid;
    if (!(p_C2(2) > 0) || cam.project(p_C2.cast<S>(), uv2_slid, nullptr) != Status::kOk) continue;
    Promotion<S> slide;
    if (promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, uv2_slid, slide) != Status::kOk) continue;
    REQUIRE(trackResidual<S>(cam, slide.y, c_mid.cast<S>(), d_mid.cast<S>(), px) == Status::kOk);
    const double expected = f * angle(sc.point - c_mid, near - c_mid);
    CHECK(double(px) == doctest::Approx(expected).epsilon(0.01).scale(sizeof(S) == 4 ? 0.05 : 1e-5));
    slid += expected > 1.0;
  }
  MESSAGE(tested << " static tracks, " << slid << " slides over 1 px in the middle view");
  CHECK(tested >= 100);
  CHECK(slid >= 50);
  // A ray pointing away from the point, a NaN: statuses.
  Scene<S> sc;
  while (!makeScene(rng, cam, 0.3, sc)) {
  }
  Promotion<S> pr;
  REQUIRE(promoteCandidate<S>(cam, sc.pose1, sc.uv1, sc.pose2, sc.uv2, pr) == Status::kOk);
  const Vec3<S> away = (sc.pose1.r_WC - sc.point.template cast<S>()).normalized();
  S px = S(0);
  CHECK(trackResidual<S>(cam, pr.y, sc.pose1.r_WC, away, px) == Status::kBehindCamera);
  Vec3<S> bad = -away;
  bad(1) = S(NAN);
  CHECK(trackResidual<S>(cam, pr.y, sc.pose1.r_WC, bad, px) == Status::kNonFinite);
  CHECK(trackResidual<S>(CameraModel<S>(), pr.y, sc.pose1.r_WC, -away, px) == Status::kInvalidArgument);
}
