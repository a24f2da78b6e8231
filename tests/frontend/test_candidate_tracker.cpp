// Candidate tracking (SPEC §7): follows a moving patch over frames to
// sub-pixel accuracy, loses it when it leaves the window, bounds its work,
// and rejects bad input.
#include <didslam/candidate_tracker.hpp>
#include <didslam/rotation.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "frontend/frontend_images.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {
TestImage gFrame;
constexpr int W = 160;
constexpr int H = 120;
}  // namespace

TEST_CASE_TEMPLATE("the tracker follows a moving patch over several frames", S, float, double) {
  // The texture moves by (1.3, −0.7) px per frame; the patch is the one
  // stored at frame 0, as a DI-D candidate keeps it.
  const double vx = 1.3;
  const double vy = -0.7;
  renderTexture(gFrame, W, H, 17u);
  Patch p;
  REQUIRE(p.extract(gFrame.view(), 60, 70) == Status::kOk);
  TrackParams params;
  params.half_window_px = 4;
  Vec2<S> last(S(60), S(70));
  double worst = 0;
  for (int k = 1; k <= 12; ++k) {
    renderTexture(gFrame, W, H, 17u, k * vx, k * vy);
    PatchMatch<S> m;
    REQUIRE(trackPatch(p, gFrame.view(), last, params, m) == Status::kOk);
    REQUIRE(m.outcome == MatchOutcome::kMatched);
    CHECK(m.evaluated == 81);
    const double ex = double(m.z.x()) - (60 + k * vx);
    const double ey = double(m.z.y()) - (70 + k * vy);
    const double e = std::sqrt(ex * ex + ey * ey);
    worst = std::fmax(worst, e);
    CHECK(e < 0.15);
    last = m.z;
  }
  MESSAGE("tracking over 12 frames: worst error " << worst << " px");
}

TEST_CASE("the tracker loses a patch that jumps out of its window") {
  renderTexture(gFrame, W, H, 17u);
  Patch p;
  REQUIRE(p.extract(gFrame.view(), 60, 70) == Status::kOk);
  renderTexture(gFrame, W, H, 17u, 14.0, 0.0);
  TrackParams params;
  params.half_window_px = 4;
  params.tau_ncc = 0.9f;
  PatchMatch<float> m;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<float>(60.0f, 70.0f), params, m) == Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.score < 0.9f);
  // With a window that reaches it, it is found again.
  params.half_window_px = 16;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<float>(60.0f, 70.0f), params, m) == Status::kOk);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == 74);
  CHECK(m.peak_y_px == 70);
  CHECK(m.evaluated == 33 * 33);
}

TEST_CASE("the tracker window is cut at the border and bounded") {
  renderTexture(gFrame, W, H, 3u);
  Patch p;
  REQUIRE(p.extract(gFrame.view(), Patch::kHalf, Patch::kHalf) == Status::kOk);
  TrackParams params;
  params.half_window_px = 3;
  PatchMatch<double> m;
  // At the top-left corner only the quarter of the window where a patch fits.
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<double>(Patch::kHalf, Patch::kHalf), params, m) ==
          Status::kOk);
  CHECK(m.evaluated == 16);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == Patch::kHalf);
  CHECK(m.peak_y_px == Patch::kHalf);
  // W = 0: the rounded pixel alone.
  params.half_window_px = 0;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<double>(40.4, 30.6), params, m) == Status::kOk);
  CHECK(m.evaluated == 1);
  CHECK(m.peak_x_px == 40);
  CHECK(m.peak_y_px == 31);
  // Far off the image: nothing evaluated, no match, no overflow.
  params.half_window_px = 8;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<double>(-1e300, 1e300), params, m) == Status::kOk);
  CHECK(m.evaluated == 0);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
}

TEST_CASE("the tracker rejects bad input") {
  renderTexture(gFrame, W, H, 3u);
  Patch p;
  REQUIRE(p.extract(gFrame.view(), 50, 50) == Status::kOk);
  const TrackParams params;
  PatchMatch<float> m;
  const Vec2<float> last(50.0f, 50.0f);
  GreyImageView bad = gFrame.view();
  bad.data = nullptr;
  CHECK(trackPatch(p, bad, last, params, m) == Status::kInvalidArgument);
  bad = gFrame.view();
  bad.width = 0;
  CHECK(trackPatch(p, bad, last, params, m) == Status::kInvalidArgument);
  bad = gFrame.view();
  bad.stride = 10;
  CHECK(trackPatch(p, bad, last, params, m) == Status::kInvalidArgument);
  CHECK(trackPatch(Patch{}, gFrame.view(), last, params, m) == Status::kInvalidArgument);
  m.evaluated = 5;
  CHECK(trackPatch(p, gFrame.view(), Vec2<float>(std::numeric_limits<float>::quiet_NaN(), 1.0f),
                   params, m) == Status::kNonFinite);
  CHECK(m.evaluated == 0);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  TrackParams bp = params;
  bp.half_window_px = -1;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp.half_window_px = TrackParams::kMaxHalfWindow_px + 1;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.tau_ncc = -1.5f;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp.tau_ncc = std::numeric_limits<float>::infinity();
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kNonFinite);
}

namespace {

template <typename S>
CameraModel<S> trackerCamera() {
  CameraIntrinsics<S> k;
  k.width = 752;
  k.height = 480;
  k.fx = k.fy = S(450);
  k.cx = S(375.5);
  k.cy = S(239.5);
  k.k1 = S(-0.28);
  k.k2 = S(0.07);
  CameraModel<S> c;
  REQUIRE(c.init(k) == Status::kOk);
  return c;
}

// q(axis-angle) for a small rotation about a unit axis.
template <typename S>
Quat<S> axisAngle(S x, S y, S z, S angle) {
  const S s = std::sin(angle / S(2));
  return Quat<S>(std::cos(angle / S(2)), s * x, s * y, s * z);
}

}  // namespace

TEST_CASE_TEMPLATE("the candidate window holds the point's true pixel at every depth it may have", S, float, double) {
  // A camera turning 2° about y and moving 3 cm between two frames (real
  // footage: ~15 px of image motion at f = 450): wherever the point lies on
  // its ray, from min_depth to far away, its projection from the new pose
  // falls inside the predicted window.
  const CameraModel<S> cam = trackerCamera<S>();
  Pose<S> prev, now;
  prev.r_WC = Vec3<S>(S(0.1), S(-0.2), S(0.05));
  prev.q_WC = axisAngle<S>(S(0), S(1), S(0), S(0.3));
  now.r_WC = prev.r_WC + Vec3<S>(S(0.03), S(0.005), S(-0.01));
  now.q_WC = axisAngle<S>(S(0), S(1), S(0), S(0.3) + S(0.035));
  const Mat3<S> R_prev = rotationMatrix(prev.q_WC);
  const Mat3<S> R_now = rotationMatrix(now.q_WC);
  const S min_depth = S(0.5);
  const S margin = S(2);
  int checked = 0;
  for (const Vec2<S>& uv : {Vec2<S>(S(375), S(240)), Vec2<S>(S(100), S(60)), Vec2<S>(S(650), S(420))}) {
    CandidateWindow<S> w;
    REQUIRE(predictCandidateWindow<S>(cam, prev, uv, now, min_depth, margin, w) == Status::kOk);
    CHECK(w.half_window_px >= 3);
    CHECK(w.half_window_px <= TrackParams::kMaxHalfWindow_px);
    CHECK(double(w.band_px) > 0.5);  // the depth is unknown: the band is not a point
    Vec2<S> xn;
    REQUIRE(cam.unproject(uv, xn, nullptr) == Status::kOk);
    const Vec3<S> ray_W = R_prev * Vec3<S>(xn.x(), xn.y(), S(1));
    for (S z : {S(0.5), S(0.8), S(1.5), S(4), S(20), S(1000)}) {
      const Vec3<S> p_W = prev.r_WC + ray_W * z;  // depth z along the optical axis
      Vec2<S> truth;
      REQUIRE(cam.project(Vec3<S>(R_now.transpose() * (p_W - now.r_WC)), truth, nullptr) ==
              Status::kOk);
      CHECK(std::abs(double(truth.x() - w.centre.x())) <= double(w.half_window_px));
      CHECK(std::abs(double(truth.y() - w.centre.y())) <= double(w.half_window_px));
      ++checked;
    }
  }
  CHECK(checked == 18);
  // Without motion the window is the margin around the pixel itself.
  CandidateWindow<S> still;
  REQUIRE(predictCandidateWindow<S>(cam, prev, Vec2<S>(S(200), S(300)), prev, min_depth, margin,
                                    still) == Status::kOk);
  CHECK(double((still.centre - Vec2<S>(S(200), S(300))).norm()) < 1e-2);
  CHECK(still.half_window_px == 2);
}

TEST_CASE_TEMPLATE("the candidate window refuses bad input and rays behind the camera", S, float, double) {
  const CameraModel<S> cam = trackerCamera<S>();
  Pose<S> prev, turned;
  turned.q_WC = axisAngle<S>(S(0), S(1), S(0), S(3.14159265358979323846));  // looking back
  CandidateWindow<S> w;
  CHECK(predictCandidateWindow<S>(cam, prev, Vec2<S>(S(375), S(240)), turned, S(0.5), S(2), w) ==
        Status::kBehindCamera);
  CHECK(predictCandidateWindow<S>(cam, prev, Vec2<S>(S(375), S(240)), prev, S(0), S(2), w) ==
        Status::kInvalidArgument);
  CHECK(predictCandidateWindow<S>(cam, prev, Vec2<S>(S(375), S(240)), prev, S(0.5), S(-1), w) ==
        Status::kInvalidArgument);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  CHECK(predictCandidateWindow<S>(cam, prev, Vec2<S>(S(375), S(240)), prev, nan, S(2), w) ==
        Status::kInvalidArgument);
  CHECK(predictCandidateWindow<S>(cam, prev, Vec2<S>(nan, S(240)), prev, S(0.5), S(2), w) !=
        Status::kOk);
}
