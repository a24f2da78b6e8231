// Every failure of solvePnP returns its status and, except for the
// "reprojects badly" verdict, leaves the result untouched.
#include <didslam/pnp.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pnp/pnp_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

// A result with recognisable contents, to see that a failure leaves it.
PnPResult<double> sentinel() {
  PnPResult<double> r;
  r.T_WC.r_WC = Vec3<double>(7, 8, 9);
  r.rms_px = -1;
  r.iterations = -1;
  return r;
}

bool untouched(const PnPResult<double>& r) {
  return r.T_WC.r_WC == Vec3<double>(7, 8, 9) && r.rms_px == -1 && r.iterations == -1;
}

Status solve(const Scene& s, int n, PnPResult<double>* out,
             const PnPParams<double>& params = PnPParams<double>{}) {
  return solvePnP(vamrCamera<double>(), s.points, n, params, out);
}

Scene scene(Layout layout, int n, unsigned seed = 11u) {
  std::mt19937 rng(seed);
  return makeScene(rng, layout, n, 0.0, vamrCamera<double>());
}

// Pixels of world points seen from T_WC (noise-free).
void project(Scene* s) {
  const CameraModel<double> cam = vamrCamera<double>();
  const Mat3<double> R_WC = rotationMatrix(s->T_WC.q_WC);
  for (int j = 0; j < s->n; ++j) {
    const Vec3<double> p_C = R_WC.transpose() * (s->points[j].X_W - s->T_WC.r_WC);
    REQUIRE(cam.project(p_C, s->points[j].uv, nullptr) == Status::kOk);
  }
}

}  // namespace

TEST_CASE("the control scene solves (so each failure below is its own cause)") {
  for (Layout layout : {Layout::kPlanar, Layout::kNonPlanar}) {
    const Scene s = scene(layout, 6);
    PnPResult<double> r;
    CHECK(solve(s, 6, &r) == Status::kOk);
    CHECK((r.T_WC.r_WC - s.T_WC.r_WC).norm() <= 1e-6);
  }
}

TEST_CASE("invalid arguments: n out of range, null pointers, invalid camera or params") {
  const Scene s = scene(Layout::kNonPlanar, kPnPMaxPoints);
  PnPResult<double> r = sentinel();
  CHECK(solve(s, 3, &r) == Status::kInvalidArgument);
  CHECK(solve(s, 0, &r) == Status::kInvalidArgument);
  CHECK(solve(s, -1, &r) == Status::kInvalidArgument);
  CHECK(solve(s, kPnPMaxPoints + 1, &r) == Status::kInvalidArgument);
  CHECK(solve(s, kPnPMaxPoints, &r) == Status::kOk);  // the bound itself is accepted
  r = sentinel();
  CHECK(solvePnP(vamrCamera<double>(), static_cast<const ReferencePoint<double>*>(nullptr), 6,
                 PnPParams<double>{}, &r) == Status::kInvalidArgument);
  CHECK(solvePnP(vamrCamera<double>(), s.points, 6, PnPParams<double>{},
                 static_cast<PnPResult<double>*>(nullptr)) ==
        Status::kInvalidArgument);
  CHECK(solvePnP(CameraModel<double>{}, s.points, 6, PnPParams<double>{}, &r) ==
        Status::kInvalidArgument);
  PnPParams<double> p;
  p.max_rms_px = 0;
  CHECK(solve(s, 6, &r, p) == Status::kInvalidArgument);
  p = PnPParams<double>{};
  p.max_iterations = 0;
  CHECK(solve(s, 6, &r, p) == Status::kInvalidArgument);
  p = PnPParams<double>{};
  p.planar_ratio = std::numeric_limits<double>::quiet_NaN();
  CHECK(solve(s, 6, &r, p) == Status::kInvalidArgument);
  CHECK(untouched(r));
}

TEST_CASE("NaN or Inf in a reference point: kNonFinite") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 5; ++field) {
    for (double bad : {nan, inf, -inf}) {
      Scene s = scene(Layout::kPlanar, 5);
      if (field < 3)
        s.points[2].X_W(field) = bad;
      else
        s.points[2].uv(field - 3) = bad;
      PnPResult<double> r = sentinel();
      CAPTURE(field);
      CHECK(solve(s, 5, &r) == Status::kNonFinite);
      CHECK(untouched(r));
    }
  }
}

TEST_CASE("a reference pixel outside the image: kOutsideImage") {
  const double uvs[][2] = {{-0.5, 100}, {100, -0.5}, {751.5, 100}, {100, 479.5}, {-1e6, -1e6}};
  for (const auto& uv : uvs) {
    Scene s = scene(Layout::kNonPlanar, 6);
    s.points[4].uv = Vec2<double>(uv[0], uv[1]);
    PnPResult<double> r = sentinel();
    CHECK(solve(s, 6, &r) == Status::kOutsideImage);
    CHECK(untouched(r));
  }
}

TEST_CASE("coincident world points: kDegenerate") {
  for (Layout layout : {Layout::kPlanar, Layout::kNonPlanar}) {
    for (int n : {4, 10}) {
      Scene s = scene(layout, n);
      s.points[n - 1].X_W = s.points[0].X_W + Vec3<double>(1e-9, 0, 0);
      PnPResult<double> r = sentinel();
      CHECK(solve(s, n, &r) == Status::kDegenerate);
      CHECK(untouched(r));
    }
  }
  // All points the same.
  Scene s = scene(Layout::kPlanar, 5);
  for (int j = 1; j < 5; ++j) s.points[j].X_W = s.points[0].X_W;
  PnPResult<double> r = sentinel();
  CHECK(solve(s, 5, &r) == Status::kDegenerate);
}

TEST_CASE("collinear world points: kDegenerate") {
  // Points on the segment between two seen points (its image stays inside:
  // barrel distortion bows lines towards the centre).
  for (int n : {4, 6, 20}) {
    Scene s = scene(Layout::kPlanar, n);
    const Vec3<double> a = s.points[0].X_W, b = s.points[1].X_W;
    for (int j = 0; j < n; ++j) s.points[j].X_W = a + (b - a) * (double(j) / (n - 1));
    project(&s);
    PnPResult<double> r = sentinel();
    CHECK(solve(s, n, &r) == Status::kDegenerate);
    CHECK(untouched(r));
  }
}

TEST_CASE("four planar points with three collinear: the homography is undetermined") {
  Scene s = scene(Layout::kPlanar, 4);
  s.points[3].X_W = 0.5 * (s.points[0].X_W + s.points[1].X_W);  // on the line of 0 and 1
  project(&s);
  PnPResult<double> r = sentinel();
  CHECK(solve(s, 4, &r) == Status::kDegenerate);
  CHECK(untouched(r));
}

TEST_CASE("pixels that only fit with the points behind the camera: kDegenerate") {
  // Mirror each world point through the camera centre: X' = 2 r_WC - X has
  // p_C' = -p_C, which a pinhole maps to the same pixel. A non-planar set
  // and its point reflection are not related by any rotation, so the only
  // pose that explains the pixels exactly has every point behind the camera.
  for (int n : {4, 6, 20}) {
    Scene s = scene(Layout::kNonPlanar, n, 31u);
    for (int j = 0; j < n; ++j) s.points[j].X_W = 2.0 * s.T_WC.r_WC - s.points[j].X_W;
    PnPResult<double> r = sentinel();
    CAPTURE(n);
    const Status st = solve(s, n, &r);
    if (n == 4) {
      // Weakness: at n = 4 EPnP can also find the mirror-image tetrahedron in
      // front, whose refinement reprojects badly: refused, as kNotConverged.
      CHECK((st == Status::kDegenerate || st == Status::kNotConverged));
    } else {
      CHECK(st == Status::kDegenerate);
      CHECK(untouched(r));
    }
  }
}

TEST_CASE("points that reproject badly: kNotConverged with the pose and its RMS") {
  for (Layout layout : {Layout::kPlanar, Layout::kNonPlanar}) {
    // One gross outlier among 10 points: moved by 40 px, the least-squares
    // pose spreads it to an RMS of several pixels.
    Scene s = scene(layout, 10);
    s.points[3].uv += Vec2<double>(40.0, -30.0);
    PnPResult<double> r = sentinel();
    CHECK(solve(s, 10, &r) == Status::kNotConverged);
    CHECK(r.rms_px > 2.0);
    CHECK(r.iterations >= 1);
    MESSAGE("one 50 px outlier in 10 points: rms ", r.rms_px, " px");
    // The same set accepted when the caller allows that RMS.
    PnPParams<double> loose;
    loose.max_rms_px = 1e3;
    CHECK(solve(s, 10, &r, loose) == Status::kOk);
  }
  // Pixels unrelated to the points (shuffled).
  Scene s = scene(Layout::kNonPlanar, 12);
  for (int j = 0; j < 6; ++j) std::swap(s.points[j].uv, s.points[11 - j].uv);
  PnPResult<double> r = sentinel();
  const Status st = solve(s, 12, &r);
  // Either no pose puts every point in front, or the best one reprojects
  // badly; both are refusals, never kOk.
  CHECK((st == Status::kNotConverged || st == Status::kDegenerate));
  if (st == Status::kNotConverged) CHECK(r.rms_px > 2.0);
}

TEST_CASE("float reports the same failures") {
  const CameraModel<float> cam = vamrCamera<float>();
  Scene s = scene(Layout::kPlanar, 6);
  ReferencePoint<float> pts[kPnPMaxPoints];
  castPoints(s, pts);
  PnPResult<float> r;
  CHECK(solvePnP(cam, pts, 6, PnPParams<float>{}, &r) == Status::kOk);
  CHECK(solvePnP(cam, pts, 3, PnPParams<float>{}, &r) == Status::kInvalidArgument);
  pts[1].uv(0) = std::numeric_limits<float>::quiet_NaN();
  CHECK(solvePnP(cam, pts, 6, PnPParams<float>{}, &r) == Status::kNonFinite);
  castPoints(s, pts);
  pts[1].uv(0) = -3.f;
  CHECK(solvePnP(cam, pts, 6, PnPParams<float>{}, &r) == Status::kOutsideImage);
  castPoints(s, pts);
  pts[1].X_W = pts[0].X_W;
  CHECK(solvePnP(cam, pts, 6, PnPParams<float>{}, &r) == Status::kDegenerate);
  castPoints(s, pts);
  pts[1].uv += Vec2<float>(40.f, 30.f);
  CHECK(solvePnP(cam, pts, 6, PnPParams<float>{}, &r) == Status::kNotConverged);
}
