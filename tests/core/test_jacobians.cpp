// Every analytic Jacobian of the core against central differences (STYLE 12),
// at seeded random points and at the awkward ones, in float and double.
#include <didslam/camera_model.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/measurement_model.hpp>
#include <didslam/motion_model.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>
#include <doctest/doctest.h>

#include <random>

#include "support/numeric_diff.hpp"

using namespace didslam;
using didslam::test::centralDifference;
using didslam::test::relativeError;

namespace {

constexpr int kRandomPoints = 200;

template <typename S>
struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  S uniform(double lo, double hi) { return S(std::uniform_real_distribution<double>(lo, hi)(gen)); }
  Vec3<S> vec3(double lo, double hi) { return Vec3<S>(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)); }
  Quat<S> unitQuat() {
    Eigen::Vector4d q;
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 4; ++i) q(i) = n(gen);
    return (q / q.norm()).cast<S>();
  }
};

/// The strongly distorted camera of the real test data (k1 = -0.30) with
/// tangential terms and k3 added so every coefficient is exercised.
template <typename S>
CameraModel<S> strongCamera() {
  CameraIntrinsics<S> k;
  k.width = 752;
  k.height = 480;
  k.fx = S(420.5);
  k.fy = S(420.6);
  k.cx = S(355.2);
  k.cy = S(250.3);
  k.k1 = S(-0.2966);
  k.k2 = S(0.0808);
  k.p1 = S(0.0012);
  k.p2 = S(-0.0009);
  k.k3 = S(-0.004);
  CameraModel<S> cam;
  REQUIRE(cam.init(k) == Status::kOk);
  return cam;
}

template <typename S>
S tol() {
  return didslam::test::DiffTolerance<S>::kTol;
}
template <typename S>
S step() {
  return didslam::test::DiffTolerance<S>::kStep;
}

}  // namespace

#define SCALARS float, double

TEST_CASE_TEMPLATE("q(u) Jacobian, random, zero and near the series switch", S, SCALARS) {
  Rng<S> rng(1);
  auto f = [](const Vec3<S>& u) { return quatFromRotationVector<S>(u, nullptr); };
  auto check = [&](const Vec3<S>& u) {
    Mat<S, 4, 3> J;
    const Quat<S> q = quatFromRotationVector<S>(u, &J);
    CHECK(std::fabs(double(q.norm()) - 1.0) < 10 * double(tol<S>()) * 1e-2);
    CHECK(relativeError(J, centralDifference<4, 3>(f, u, step<S>())) < tol<S>());
  };
  for (int i = 0; i < kRandomPoints; ++i) check(rng.vec3(-1.5, 1.5));
  check(Vec3<S>::Zero());
  check(Vec3<S>(S(1e-6), S(-2e-6), S(1e-7)));
  const S sw = sizeof(S) == 4 ? S(0.1) : S(1e-2);  // the series threshold
  for (S f_ : {S(0.999), S(1.001)}) check(Vec3<S>(sw * f_, S(0), S(0)));
  // At zero the Jacobian is exactly [0; I/2].
  Mat<S, 4, 3> J0;
  quatFromRotationVector<S>(Vec3<S>::Zero(), &J0);
  CHECK(J0.row(0).norm() == S(0));
  CHECK((J0.template bottomRows<3>() - Mat3<S>::Identity() / S(2)).norm() == S(0));
}

TEST_CASE_TEMPLATE("rotation matrix agrees with quaternion products and its Jacobians", S, SCALARS) {
  Rng<S> rng(2);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Quat<S> q = rng.unitQuat();
    const Vec3<S> v = rng.vec3(-3, 3);
    // R(q) v is the vector part of q ⊗ (0, v) ⊗ q*, an independent formula.
    Quat<S> pv(S(0), v(0), v(1), v(2)), qc(q(0), -q(1), -q(2), -q(3));
    const Quat<S> rotated = quatMultiply(quatMultiply(q, pv), qc);
    CHECK(relativeError(rotationMatrix(q).lazyProduct(v), rotated.template tail<3>()) < tol<S>());
    auto fr = [&](const Quat<S>& qq) { return Vec3<S>(rotationMatrix(qq).lazyProduct(v)); };
    auto fi = [&](const Quat<S>& qq) {
      return Vec3<S>(rotationMatrix(qq).transpose().lazyProduct(v));
    };
    CHECK(relativeError(jacobianRotate(q, v), centralDifference<3, 4>(fr, q, step<S>())) < tol<S>());
    CHECK(relativeError(jacobianRotateInverse(q, v), centralDifference<3, 4>(fi, q, step<S>())) <
          tol<S>());
    // The rotation vector inverts q(u).
    const Vec3<S> u = rng.vec3(-1.5, 1.5);
    CHECK(relativeError(rotationVectorFromQuat<S>(quatFromRotationVector<S>(u, nullptr)), u) <
          tol<S>());
  }
  // The identity rotation.
  const Quat<S> id(S(1), S(0), S(0), S(0));
  const Vec3<S> v(S(1), S(2), S(3));
  auto fi = [&](const Quat<S>& qq) { return Vec3<S>(rotationMatrix(qq).transpose().lazyProduct(v)); };
  CHECK(relativeError(jacobianRotateInverse(id, v), centralDifference<3, 4>(fi, id, step<S>())) <
        tol<S>());
}

TEST_CASE_TEMPLATE("normalisation Jacobian", S, SCALARS) {
  Rng<S> rng(3);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Quat<S> q = rng.unitQuat() * rng.uniform(0.5, 2.0);
    Mat4<S> J;
    normalisedQuat<S>(q, &J);
    auto f = [](const Quat<S>& qq) { return normalisedQuat<S>(qq, nullptr); };
    CHECK(relativeError(J, centralDifference<4, 4>(f, q, step<S>())) < tol<S>());
  }
}

TEST_CASE_TEMPLATE("distortion and projection Jacobians, centre to border", S, SCALARS) {
  const CameraModel<S> cam = strongCamera<S>();
  Rng<S> rng(4);
  int border_points = 0;
  for (int i = 0; i < 4 * kRandomPoints; ++i) {
    // Normalised coordinates out to the image corners of this lens
    // (|x_n| ~ 1.1), depth 0.2 to 20 m.
    const S z = rng.uniform(0.2, 20.0);
    const Vec3<S> p(rng.uniform(-1.1, 1.1) * z, rng.uniform(-0.75, 0.75) * z, z);
    Vec2<S> uv;
    Mat<S, 2, 3> J;
    if (cam.project(p, uv, &J) != Status::kOk) continue;
    if (!cam.inImage(uv, S(0))) continue;
    if (!cam.inImage(uv, S(20))) ++border_points;
    auto f = [&](const Vec3<S>& pp) {
      Vec2<S> out;
      REQUIRE(cam.project(pp, out, nullptr) == Status::kOk);
      return out;
    };
    CHECK(relativeError(J, centralDifference<2, 3>(f, p, step<S>())) < tol<S>());
    const Vec2<S> xn(p(0) / p(2), p(1) / p(2));
    Mat2<S> Jd;
    cam.distort(xn, &Jd);
    auto fd = [&](const Vec2<S>& x) { return cam.distort(x, nullptr); };
    CHECK(relativeError(Jd, centralDifference<2, 2>(fd, xn, step<S>())) < tol<S>());
  }
  CHECK(border_points > 10);  // the border band was really exercised
  Vec2<S> uv;
  CHECK(cam.project(Vec3<S>(S(1), S(1), S(0)), uv, nullptr) == Status::kBehindCamera);
  CHECK(cam.project(Vec3<S>(S(1), S(1), S(-2)), uv, nullptr) == Status::kBehindCamera);
}

TEST_CASE_TEMPLATE("unprojection inverts projection, with its Jacobian", S, SCALARS) {
  const CameraModel<S> cam = strongCamera<S>();
  Rng<S> rng(5);
  for (int i = 0; i < kRandomPoints; ++i) {
    // Every pixel of the image, corners included.
    const Vec2<S> uv(rng.uniform(0, 751), rng.uniform(0, 479));
    Vec2<S> xn;
    Mat2<S> J;
    REQUIRE(cam.unproject(uv, xn, &J) == Status::kOk);
    Vec2<S> back;
    REQUIRE(cam.project(Vec3<S>(xn(0), xn(1), S(1)), back, nullptr) == Status::kOk);
    CHECK((back - uv).norm() < (sizeof(S) == 4 ? S(2e-3) : S(1e-6)));
    auto f = [&](const Vec2<S>& p) {
      Vec2<S> out;
      REQUIRE(cam.unproject(p, out, nullptr) == Status::kOk);
      return out;
    };
    // Pixel steps: the float function is smooth only to its 1e-3 px tolerance.
    const S h = sizeof(S) == 4 ? S(0.2) : S(1e-4);
    CHECK(relativeError(J, centralDifference<2, 2>(f, uv, h / std::max(S(1), uv.maxCoeff()))) <
          tol<S>());
  }
  Vec2<S> xn;
  CHECK(cam.unproject(Vec2<S>(S(NAN), S(3)), xn, nullptr) == Status::kNonFinite);
}

TEST_CASE_TEMPLATE("camera init rejects bad intrinsics and keeps the old ones", S, SCALARS) {
  CameraModel<S> cam = strongCamera<S>();
  CameraIntrinsics<S> bad = cam.intrinsics();
  bad.fx = S(NAN);
  CHECK(cam.init(bad) == Status::kNonFinite);
  bad = cam.intrinsics();
  bad.fy = S(-1);
  CHECK(cam.init(bad) == Status::kInvalidArgument);
  bad = cam.intrinsics();
  bad.width = 0;
  CHECK(cam.init(bad) == Status::kInvalidArgument);
  CHECK(cam.intrinsics().fx == strongCamera<S>().intrinsics().fx);
  CameraModel<S> unset;
  Vec2<S> uv;
  CHECK(unset.project(Vec3<S>(S(0), S(0), S(1)), uv, nullptr) == Status::kInvalidArgument);
}

TEST_CASE_TEMPLATE("projection refuses points past the distortion's fold", S, SCALARS) {
  // The synthetic camera's lens (k1 = -0.1 alone): r (1 + k1 r²) grows up
  // to r = 1 / sqrt(3 |k1|) (61.3° off the axis) and then turns back, so a
  // point 72° off the axis would land 9° off it, inside the image, where
  // the engine would search for a feature far out of view.
  CameraIntrinsics<S> k;
  k.width = 424;
  k.height = 240;
  k.fx = k.fy = S(320);
  k.cx = S(211.5);
  k.cy = S(119.5);
  k.k1 = S(-0.1);
  CameraModel<S> cam;
  REQUIRE(cam.init(k) == Status::kOk);
  const double fold = 1.0 / std::sqrt(0.3);
  CHECK(double(cam.foldRadius()) == doctest::Approx(fold).epsilon(1e-5));
  Vec2<S> uv;
  const double inside = 60.0 * 3.14159265358979 / 180.0, past = 72.0 * 3.14159265358979 / 180.0;
  CHECK(cam.project(Vec3<S>(S(std::tan(inside)), S(0), S(1)), uv, nullptr) == Status::kOk);
  CHECK(double(uv(0)) > 211.5 + 320.0);  // outside the image, as it should be
  const Vec2<S> xn_past(S(std::tan(past)), S(0));
  const Vec2<S> folded = cam.distort(xn_past, nullptr);
  CHECK(double(folded(0)) * 320.0 < 211.5);  // the polynomial alone puts it in the image
  CHECK(cam.project(Vec3<S>(xn_past(0), S(0), S(1)), uv, nullptr) == Status::kOutsideImage);
  CHECK(cam.project(Vec3<S>(S(0), -xn_past(0), S(1)), uv, nullptr) == Status::kOutsideImage);
  // A lens whose polynomial grows everywhere in range has no fold: the real
  // sequences' k1 = -0.30, k2 = 0.08 (slope 1 - 0.9 r² + 0.4 r⁴ > 0).
  k.k1 = S(-0.30);
  k.k2 = S(0.08);
  REQUIRE(cam.init(k) == Status::kOk);
  CHECK(double(cam.foldRadius()) == doctest::Approx(CameraModel<S>::kFoldSearchRadius));
  CHECK(cam.project(Vec3<S>(xn_past(0), S(0), S(1)), uv, nullptr) == Status::kOk);
  CHECK(cam.project(Vec3<S>(S(11), S(0), S(1)), uv, nullptr) == Status::kOutsideImage);  // 85°
  // A fold from k3 alone: 1 + 7 k3 r⁶ = 0 at r = (-1 / (7 k3))^(1/6).
  k.k1 = S(0);
  k.k2 = S(0);
  k.k3 = S(-0.001);
  REQUIRE(cam.init(k) == Status::kOk);
  CHECK(double(cam.foldRadius()) == doctest::Approx(std::pow(1.0 / 0.007, 1.0 / 6.0)).epsilon(1e-5));
}

TEST_CASE_TEMPLATE("inverse-depth conversions and their Jacobians", S, SCALARS) {
  using L = StateLayout;
  Rng<S> rng(6);
  for (int i = 0; i < kRandomPoints; ++i) {
    const Vec3<S> a = rng.vec3(-2, 2);
    Vec3<S> d = rng.vec3(-5, 5);
    if (d.norm() < S(0.3)) continue;
    const Vec3<S> p = a + d;
    Vec6<S> y;
    Mat<S, 6, 3> J_y_p, J_y_a;
    REQUIRE(euclideanToInverseDepth<S>(a, p, y, &J_y_p, &J_y_a) == Status::kOk);
    auto fp = [&](const Vec3<S>& pp) {
      Vec6<S> out;
      REQUIRE(euclideanToInverseDepth<S>(a, pp, out, nullptr, nullptr) == Status::kOk);
      return out;
    };
    auto fa = [&](const Vec3<S>& aa) {
      Vec6<S> out;
      REQUIRE(euclideanToInverseDepth<S>(aa, p, out, nullptr, nullptr) == Status::kOk);
      return out;
    };
    CHECK(relativeError(J_y_p, centralDifference<6, 3>(fp, p, step<S>())) < tol<S>());
    CHECK(relativeError(J_y_a, centralDifference<6, 3>(fa, a, step<S>())) < tol<S>());
    // Round trip and the forward Jacobian.
    Vec3<S> back;
    Mat<S, 3, 6> J_p_y;
    REQUIRE(inverseDepthToEuclidean<S>(y, back, &J_p_y) == Status::kOk);
    CHECK(relativeError(back, p) < tol<S>());
    auto fy = [](const Vec6<S>& yy) {
      Vec3<S> out;
      REQUIRE(inverseDepthToEuclidean<S>(yy, out, nullptr) == Status::kOk);
      return out;
    };
    CHECK(relativeError(J_p_y, centralDifference<3, 6>(fy, y, step<S>())) < tol<S>());
    // The ray is unit and points at p.
    const Vec3<S> m = rayDirection<S>(y(L::kTheta), y(L::kPhi), nullptr, nullptr);
    CHECK(std::fabs(double(m.norm()) - 1.0) < double(tol<S>()));
    CHECK(relativeError(m, Vec3<S>(d / d.norm())) < tol<S>());
  }
  Vec6<S> y;
  const Vec3<S> a(S(1), S(2), S(3));
  CHECK(euclideanToInverseDepth<S>(a, a, y, nullptr, nullptr) == Status::kDegenerate);
  CHECK(euclideanToInverseDepth<S>(a, Vec3<S>(S(1), S(5), S(3)), y, nullptr, nullptr) ==
        Status::kDegenerate);  // straight along y: theta undefined
  Vec6<S> at_infinity;
  at_infinity << S(0), S(0), S(0), S(0.1), S(0.2), S(0);
  Vec3<S> p;
  CHECK(inverseDepthToEuclidean<S>(at_infinity, p, nullptr) == Status::kDegenerate);
}

TEST_CASE_TEMPLATE("motion model F_v and G_v, moving and at zero rotation", S, SCALARS) {
  using L = StateLayout;
  Rng<S> rng(7);
  for (int i = 0; i < kRandomPoints; ++i) {
    CameraState<S> xv;
    xv.template segment<3>(L::kR) = rng.vec3(-3, 3);
    xv.template segment<4>(L::kQ) = rng.unitQuat();
    xv.template segment<3>(L::kV) = rng.vec3(-1, 1);
    xv.template segment<3>(L::kW) = i == 0 ? Vec3<S>::Zero() : rng.vec3(-2, 2);
    const S dt = rng.uniform(0.01, 0.2);
    Mat<S, 13, 13> F;
    Mat<S, 13, 6> G;
    predictCameraState<S>(xv, dt, &F, &G);
    auto fx = [&](const CameraState<S>& x) { return predictCameraState<S>(x, dt, nullptr, nullptr); };
    CHECK(relativeError(F, centralDifference<13, 13>(fx, xv, step<S>())) < tol<S>());
    // G: the impulses V, Omega add to v and w (Eq. 5).
    auto fu = [&](const Vec6<S>& imp) {
      CameraState<S> x = xv;
      x.template segment<3>(L::kV) += imp.template head<3>();
      x.template segment<3>(L::kW) += imp.template tail<3>();
      CameraState<S> out = predictCameraState<S>(x, dt, nullptr, nullptr);
      // v' = v + V and w' = w + Omega already hold in x; f_v carries them.
      return out;
    };
    CHECK(relativeError(G, centralDifference<13, 6>(fu, Vec6<S>(Vec6<S>::Zero()), step<S>())) < tol<S>());
  }
}

TEST_CASE_TEMPLATE("measurement Jacobians: random, rho -> 0, border, strong distortion", S, SCALARS) {
  using L = StateLayout;
  const CameraModel<S> cam = strongCamera<S>();
  Rng<S> rng(8);
  int tested = 0, at_infinity = 0, near_border = 0, identity_rotation = 0;
  for (int i = 0; i < 20 * kRandomPoints && tested < 4 * kRandomPoints; ++i) {
    Mat<S, 7, 1> pose;
    pose.template segment<3>(L::kR) = rng.vec3(-1, 1);
    // Every tenth pose has exactly zero rotation.
    pose.template segment<4>(L::kQ) =
        i % 10 == 0 ? Quat<S>(S(1), S(0), S(0), S(0)) : rng.unitQuat();
    // A point in front of the camera, seen from an anchor nearby.
    const Mat3<S> R_WC = rotationMatrix<S>(pose.template segment<4>(L::kQ));
    const S z = rng.uniform(0.3, 10.0);
    const Vec3<S> p_C(rng.uniform(-1.0, 1.0) * z, rng.uniform(-0.7, 0.7) * z, z);
    const Vec3<S> p_W = R_WC.lazyProduct(p_C) + pose.template segment<3>(L::kR);
    const Vec3<S> anchor = pose.template segment<3>(L::kR) + rng.vec3(-0.2, 0.2);
    Vec6<S> y;
    if (euclideanToInverseDepth<S>(anchor, p_W, y, nullptr, nullptr) != Status::kOk) continue;
    if (i % 7 == 0) {
      y(L::kRho) = S(0);  // a point at infinity: Eq. 8 rho-scaled stays finite
      ++at_infinity;
    } else if (i % 7 == 1) {
      y(L::kRho) = S(1e-6);
    }
    Vec2<S> h;
    FeatureJacobian<S> J;
    if (predictFeaturePixel(cam, pose, y, h, &J) != Status::kOk) continue;
    if (!cam.inImage(h, S(0))) continue;
    ++tested;
    if (!cam.inImage(h, S(15))) ++near_border;
    if (i % 10 == 0) ++identity_rotation;
    auto fpose = [&](const Mat<S, 7, 1>& pp) {
      Vec2<S> out;
      REQUIRE(predictFeaturePixel<S>(cam, pp, y, out, nullptr) == Status::kOk);
      return out;
    };
    auto fy = [&](const Vec6<S>& yy) {
      Vec2<S> out;
      REQUIRE(predictFeaturePixel<S>(cam, pose, yy, out, nullptr) == Status::kOk);
      return out;
    };
    // Pixel Jacobians are large (f ~ 420): compare relative to their size.
    CHECK(relativeError(J.J_h_pose, centralDifference<2, 7>(fpose, pose, step<S>())) <
          S(10) * tol<S>());
    CHECK(relativeError(J.J_h_yi, centralDifference<2, 6>(fy, y, step<S>())) < S(10) * tol<S>());
  }
  CHECK(tested >= 2 * kRandomPoints);
  CHECK(at_infinity > 10);
  CHECK(near_border > 5);
  CHECK(identity_rotation > 10);
}
