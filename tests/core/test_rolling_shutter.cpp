// The rolling shutter (rolling_shutter.hpp, the rolling-shutter
// predictFeaturePixel): row times, the pose at a row against the motion
// model, the prediction against a brute-force search over rows, and its
// Jacobian against central differences at the row time held fixed.
#include <didslam/filter.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/measurement_model.hpp>
#include <didslam/motion_model.hpp>
#include <didslam/rolling_shutter.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <utility>

#include "support/numeric_diff.hpp"

using namespace didslam;
using didslam::test::centralDifference;
using didslam::test::relativeError;

namespace {

using L = StateLayout;

// TUM fr1's camera (640x480, strong k1..k3) with a 30 ms readout.
template <typename S>
CameraIntrinsics<S> rollingIntrinsics(S readout_s) {
  CameraIntrinsics<S> k;
  k.width = 640;
  k.height = 480;
  k.fx = S(517.3);
  k.fy = S(516.5);
  k.cx = S(318.6);
  k.cy = S(255.3);
  k.k1 = S(0.2624);
  k.k2 = S(-0.9531);
  k.p1 = S(-0.0054);
  k.p2 = S(0.0026);
  k.k3 = S(1.1633);
  k.readout_s = readout_s;
  return k;
}

template <typename S>
Pose<S> poseOf(const Mat<S, 7, 1>& v) {
  Pose<S> p;
  p.r_WC = v.template segment<3>(L::kR);
  p.q_WC = v.template segment<4>(L::kQ);
  return p;
}

template <typename S>
Mat<S, 7, 1> vectorOf(const Pose<S>& p) {
  Mat<S, 7, 1> v;
  v << p.r_WC, p.q_WC;
  return v;
}

// A feature in front of the camera at a pixel chosen over the image, depth z.
template <typename S>
Vec6<S> featureAt(const CameraModel<S>& cam, const Pose<S>& pose, const Vec2<S>& uv, S z) {
  Vec2<S> xn;
  REQUIRE(cam.unproject(uv, xn, nullptr) == Status::kOk);
  const Vec3<S> p_W = rotationMatrix(pose.q_WC).lazyProduct(Vec3<S>(xn(0) * z, xn(1) * z, z)) + pose.r_WC;
  const Vec3<S> anchor = pose.r_WC + Vec3<S>(S(0.05), S(-0.02), S(0.01));
  Vec6<S> y;
  REQUIRE(euclideanToInverseDepth<S>(anchor, p_W, y, nullptr, nullptr) == Status::kOk);
  return y;
}

}  // namespace

#define SCALARS float, double

TEST_CASE_TEMPLATE("row times: zero for a global shutter, the readout across the rows", S, SCALARS) {
  const CameraIntrinsics<S> global = rollingIntrinsics<S>(S(0));
  for (S v : {S(-50), S(0), S(239.5), S(479), S(900)}) CHECK(rowTime(global, v) == S(0));
  const CameraIntrinsics<S> k = rollingIntrinsics<S>(S(0.03));
  CHECK(rowTime(k, S(0)) == doctest::Approx(-0.015));
  CHECK(rowTime(k, S(479)) == doctest::Approx(0.015));
  CHECK(rowTime(k, S(239.5)) == doctest::Approx(0.0).epsilon(1e-6));
  // Off the image: the nearer edge's time, so far-off predictions stay bounded.
  CHECK(rowTime(k, S(-1000)) == rowTime(k, S(0)));
  CHECK(rowTime(k, S(1e9)) == rowTime(k, S(479)));
  CHECK(rowTime(k, S(NAN)) == rowTime(k, S(0)));
}

TEST_CASE_TEMPLATE("the pose at a row time is the motion model's over that time", S, SCALARS) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 50; ++t) {
    CameraState<S> xv;
    for (int i = 0; i < L::kCameraDim; ++i) xv(i) = S(u(gen));
    xv.template segment<4>(L::kQ).normalize();
    const S tau = S(0.02 * u(gen));
    const CameraState<S> ref = predictCameraState<S>(xv, tau, nullptr, nullptr);  // Eq. 5, no impulse
    CameraMotion<S> m;
    m.v_W = xv.template segment<3>(L::kV);
    m.w_C = xv.template segment<3>(L::kW);
    Pose<S> p;
    p.r_WC = xv.template segment<3>(L::kR);
    p.q_WC = xv.template segment<4>(L::kQ);
    Mat4<S> J_q;
    const Pose<S> at = poseAtTime(p, m, tau, &J_q);
    CHECK((at.r_WC - ref.template segment<3>(L::kR)).norm() < S(1e-6));
    CHECK((at.q_WC - ref.template segment<4>(L::kQ)).norm() < S(1e-6));
    auto f = [&](const Vec4<S>& q) { return poseAtTime<S>(Pose<S>{p.r_WC, q}, m, tau, nullptr).q_WC; };
    CHECK(relativeError(J_q, centralDifference<4, 4>(f, p.q_WC, didslam::test::DiffTolerance<S>::kStep)) <
          S(10) * didslam::test::DiffTolerance<S>::kTol);
  }
}

TEST_CASE_TEMPLATE("rolling-shutter prediction: the row it is seen at, against brute force", S, SCALARS) {
  CameraModel<S> global_cam, cam;
  REQUIRE(global_cam.init(rollingIntrinsics<S>(S(0))) == Status::kOk);
  REQUIRE(cam.init(rollingIntrinsics<S>(S(0.03))) == Status::kOk);
  Pose<S> pose;
  pose.r_WC = Vec3<S>(S(0.1), S(-0.2), S(0.3));
  pose.q_WC = quatFromRotationVector<S>(Vec3<S>(S(0.2), S(-0.4), S(0.1)), nullptr);
  CameraMotion<S> motion;  // TUM's fastest: 154 deg/s, about every axis, and 0.5 m/s
  motion.w_C = Vec3<S>(S(1.9), S(-1.2), S(0.8));
  motion.v_W = Vec3<S>(S(0.3), S(0.2), S(-0.3));
  const Mat<S, 7, 1> pv = vectorOf(pose);
  int tested = 0;
  double largest_shift = 0;
  for (int gy = 0; gy < 5; ++gy)
    for (int gx = 0; gx < 5; ++gx) {
      const Vec2<S> uv(S(40 + 140 * gx), S(30 + 105 * gy));
      const Vec6<S> y = featureAt(global_cam, pose, uv, S(0.8 + 0.5 * gx));
      Vec2<S> h_global, h;
      FeatureJacobian<S> J_global, J;
      REQUIRE(predictFeaturePixel(global_cam, pv, motion, y, h_global, &J_global) == Status::kOk);
      // A global shutter is exactly the global-shutter model, whatever the motion.
      Vec2<S> h_plain;
      FeatureJacobian<S> J_plain;
      REQUIRE(predictFeaturePixel(cam, pv, y, h_plain, &J_plain) == Status::kOk);
      CHECK(h_global == h_plain);
      CHECK(J_global.J_h_pose == J_plain.J_h_pose);
      if (predictFeaturePixel(cam, pv, motion, y, h, &J) != Status::kOk) continue;
      if (!cam.inImage(h, S(2))) continue;
      ++tested;
      largest_shift = std::fmax(largest_shift, double((h - h_global).norm()));
      // Brute force: the row v* where the row's own projection lands on v*,
      // bracketed over every image row, then bisected.
      auto rowGap = [&](double v) {
        const Pose<S> at = poseAtRow<S>(cam.intrinsics(), pose, motion, S(v), nullptr);
        Vec2<S> p;
        REQUIRE(predictFeaturePixel<S>(cam, vectorOf(at), y, p, nullptr) == Status::kOk);
        return double(p(1)) - v;
      };
      double lo = -1, hi = -1;
      for (int v = 0; v + 1 < 480; ++v)
        if ((rowGap(v) <= 0) != (rowGap(v + 1) <= 0)) {
          lo = v;
          hi = v + 1;
          break;
        }
      REQUIRE(lo >= 0);
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((rowGap(lo) <= 0) == (rowGap(mid) <= 0) ? lo : hi) = mid;
      }
      const Pose<S> at_star = poseAtRow<S>(cam.intrinsics(), pose, motion, S(lo), nullptr);
      Vec2<S> h_star;
      REQUIRE(predictFeaturePixel<S>(cam, vectorOf(at_star), y, h_star, nullptr) == Status::kOk);
      CHECK((h - h_star).norm() < (sizeof(S) == 4 ? S(2e-2) : S(1e-4)));
      // J at the row time held fixed: the derivative of the projection from
      // poseAtTime(pose', motion, tau*) with respect to pose'.
      const S tau = rowTime(cam.intrinsics(), h(1));
      auto f = [&](const Mat<S, 7, 1>& p) {
        Vec2<S> out;
        REQUIRE(predictFeaturePixel<S>(cam, vectorOf(poseAtTime<S>(poseOf(p), motion, tau, nullptr)), y, out,
                                    nullptr) == Status::kOk);
        return out;
      };
      CHECK(relativeError(J.J_h_pose, centralDifference<2, 7>(f, pv, didslam::test::DiffTolerance<S>::kStep)) <
            S(10) * didslam::test::DiffTolerance<S>::kTol);
    }
  CHECK(tested >= 20);
  CHECK(largest_shift > 10.0);  // the motion is fast enough to matter: pixels, not hundredths
}

TEST_CASE_TEMPLATE("camera init takes a readout in [0, 1] s only", S, SCALARS) {
  CameraModel<S> cam;
  CHECK(cam.init(rollingIntrinsics<S>(S(0.03))) == Status::kOk);
  CHECK(cam.init(rollingIntrinsics<S>(S(-0.001))) == Status::kInvalidArgument);
  CHECK(cam.init(rollingIntrinsics<S>(S(1.5))) == Status::kInvalidArgument);
  CHECK(cam.init(rollingIntrinsics<S>(S(NAN))) == Status::kNonFinite);
  CHECK(cam.intrinsics().readout_s == S(0.03));  // the old ones kept
}

TEST_CASE("the filter predicts a feature from its own row, with the state's v_W and omega_C") {
  using F = Filter<ConfigD>;
  static F filter;  // large: not on the stack
  CameraState<double> xv = CameraState<double>::Zero();
  xv.segment<3>(L::kR) = Vec3<double>(0.1, -0.2, 0.3);
  xv.segment<4>(L::kQ) = quatFromRotationVector<double>(Vec3<double>(0.2, -0.4, 0.1), nullptr);
  xv.segment<3>(L::kV) = Vec3<double>(0.3, 0.2, -0.3);
  xv.segment<3>(L::kW) = Vec3<double>(1.9, -1.2, 0.8);
  REQUIRE(filter.reset(xv, CameraCovariance<double>::Identity() * 1e-4) == Status::kOk);
  CameraModel<double> global_cam, cam;
  REQUIRE(global_cam.init(rollingIntrinsics<double>(0.0)) == Status::kOk);
  REQUIRE(cam.init(rollingIntrinsics<double>(0.03)) == Status::kOk);
  const Pose<double> pose = filter.pose();
  const Vec6<double> y = featureAt(global_cam, pose, Vec2<double>(400, 420), 1.5);
  int slot = -1;
  REQUIRE(filter.addFeature(y, Mat<double, 6, 13>::Zero(), Mat6<double>::Identity() * 1e-4, &slot) ==
          Status::kOk);
  Measurement<double> m;
  REQUIRE(filter.predictMeasurement(slot, cam, m) == Status::kOk);
  // The same prediction from the state's own velocities, and not from others.
  CameraMotion<double> motion;
  motion.v_W = xv.segment<3>(L::kV);
  motion.w_C = xv.segment<3>(L::kW);
  Vec2<double> h, h_swapped, h_global;
  REQUIRE(predictFeaturePixel<double>(cam, vectorOf(pose), motion, filter.feature(slot), h, nullptr) ==
          Status::kOk);
  std::swap(motion.v_W, motion.w_C);
  REQUIRE(predictFeaturePixel<double>(cam, vectorOf(pose), motion, filter.feature(slot), h_swapped,
                                      nullptr) == Status::kOk);
  REQUIRE(predictFeaturePixel<double>(cam, vectorOf(pose), filter.feature(slot), h_global, nullptr) ==
          Status::kOk);
  CHECK(m.h == h);
  CHECK((m.h - h_swapped).norm() > 1.0);
  CHECK((m.h - h_global).norm() > 5.0);  // a row near the bottom: far from the time stamp's
}
