// Candidate tracking (SPEC §7): follows a moving patch over frames to
// sub-pixel accuracy, loses it when it leaves the window, bounds its work,
// and rejects bad input.
#include <didslam/candidate_tracker.hpp>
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
  params.halfWindow_px = 4;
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
  params.halfWindow_px = 4;
  params.tauNcc = 0.9f;
  PatchMatch<float> m;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<float>(60.0f, 70.0f), params, m) == Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.score < 0.9f);
  // With a window that reaches it, it is found again.
  params.halfWindow_px = 16;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<float>(60.0f, 70.0f), params, m) == Status::kOk);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peakX_px == 74);
  CHECK(m.peakY_px == 70);
  CHECK(m.evaluated == 33 * 33);
}

TEST_CASE("the tracker window is cut at the border and bounded") {
  renderTexture(gFrame, W, H, 3u);
  Patch p;
  REQUIRE(p.extract(gFrame.view(), Patch::kHalf, Patch::kHalf) == Status::kOk);
  TrackParams params;
  params.halfWindow_px = 3;
  PatchMatch<double> m;
  // At the top-left corner only the quarter of the window where a patch fits.
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<double>(Patch::kHalf, Patch::kHalf), params, m) ==
          Status::kOk);
  CHECK(m.evaluated == 16);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peakX_px == Patch::kHalf);
  CHECK(m.peakY_px == Patch::kHalf);
  // W = 0: the rounded pixel alone.
  params.halfWindow_px = 0;
  REQUIRE(trackPatch(p, gFrame.view(), Vec2<double>(40.4, 30.6), params, m) == Status::kOk);
  CHECK(m.evaluated == 1);
  CHECK(m.peakX_px == 40);
  CHECK(m.peakY_px == 31);
  // Far off the image: nothing evaluated, no match, no overflow.
  params.halfWindow_px = 8;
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
  bp.halfWindow_px = -1;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp.halfWindow_px = TrackParams::kMaxHalfWindow_px + 1;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.tauNcc = -1.5f;
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kInvalidArgument);
  bp.tauNcc = std::numeric_limits<float>::infinity();
  CHECK(trackPatch(p, gFrame.view(), last, bp, m) == Status::kNonFinite);
}
