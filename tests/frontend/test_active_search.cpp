// Active search (SPEC §4, Eq. 9, Algorithm 5): exact integer and sub-pixel
// shifts, the ellipse and box against a brute-force region, a decoy outside
// the gate, the area limit, and bad input. Prints the time per search.
#include <didslam/active_search.hpp>
#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <limits>

#include "frontend/frontend_images.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

TestImage gA;
TestImage gB;
constexpr int W = 160;
constexpr int H = 120;

template <typename S>
Mat2<S> cov(double a, double b, double c) {
  Mat2<S> m;
  m << S(a), S(b), S(b), S(c);
  return m;
}

// Independent reference for the region: Eq. 9 with an explicit inverse in
// double, the box, and where a patch fits, over every pixel of the image.
int bruteForceRegion(const GreyImageView& image, double hx, double hy, const Eigen::Matrix2d& Si,
                     double gate, double n_sigma) {
  const Eigen::Matrix2d inv = Si.inverse();
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (!patchFits(image, x, y)) continue;
      const Eigen::Vector2d d(x - hx, y - hy);
      if (std::fabs(d.x()) > n_sigma * std::sqrt(Si(0, 0))) continue;
      if (std::fabs(d.y()) > n_sigma * std::sqrt(Si(1, 1))) continue;
      if (d.dot(inv * d) <= gate) ++n;
    }
  }
  return n;
}

void pastePatch(TestImage& img, const Patch& p, int cx, int cy, int perturb) {
  for (int r = 0; r < Patch::kSize; ++r)
    for (int c = 0; c < Patch::kSize; ++c) {
      int v = p.pixels()[r * Patch::kSize + c] + (((r + c) % 2) ? perturb : -perturb);
      img.at(cx - Patch::kHalf + c, cy - Patch::kHalf + r) = toGrey(v);
    }
}

// A copy degraded by uniform noise of ±amplitude grey levels from a small
// generator (not the alternating ±perturb of pastePatch, which 2 x 2 block
// sums cancel exactly).
void pasteNoisy(TestImage& img, const Patch& p, int cx, int cy, int amplitude, std::uint32_t& rng) {
  for (int r = 0; r < Patch::kSize; ++r)
    for (int c = 0; c < Patch::kSize; ++c) {
      rng = rng * 1664525u + 1013904223u;
      const int noise = int((rng >> 8) % std::uint32_t(2 * amplitude + 1)) - amplitude;
      img.at(cx - Patch::kHalf + c, cy - Patch::kHalf + r) =
          toGrey(p.pixels()[r * Patch::kSize + c] + noise);
    }
}

}  // namespace

TEST_CASE_TEMPLATE("active search finds an integer shift exactly", S, float, double) {
  renderTexture(gA, W, H, 21u);
  renderTexture(gB, W, H, 21u, 3.0, -2.0);  // texture moved by (3, −2)
  Patch p;
  REQUIRE(p.extract(gA.view(), 60, 50) == Status::kOk);
  ActiveSearchParams<S> params;
  params.subpixel = false;
  PatchMatch<S> m;
  REQUIRE(activeSearch(p, gB.view(), Vec2<S>(S(62.3), S(49.1)), cov<S>(4, 0.5, 4), params, m) ==
          Status::kOk);
  REQUIRE(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == 63);
  CHECK(m.peak_y_px == 48);
  CHECK(m.z.x() == S(63));
  CHECK(m.z.y() == S(48));
  CHECK(m.score == doctest::Approx(1.0f).epsilon(1e-6));
  CHECK(m.evaluated > 50);
  CHECK(m.evaluated == m.region_pixels);

  params.subpixel = true;
  REQUIRE(activeSearch(p, gB.view(), Vec2<S>(S(62.3), S(49.1)), cov<S>(4, 0.5, 4), params, m) ==
          Status::kOk);
  REQUIRE(m.outcome == MatchOutcome::kMatched);
  CHECK(std::fabs(double(m.z.x()) - 63.0) < 0.05);
  CHECK(std::fabs(double(m.z.y()) - 48.0) < 0.05);
}

TEST_CASE_TEMPLATE("active search finds a sub-pixel shift within 0.1 px", S, float, double) {
  renderTexture(gA, W, H, 33u);
  const double shifts[][2] = {{0.25, -0.4}, {0.5, 0.5}, {-0.3, 0.15}, {2.7, -1.6},
                              {-0.45, -0.1}, {1.1, 0.9}, {0.0, 0.35}, {-2.2, 1.5}};
  const int centres[][2] = {{40, 40}, {80, 60}, {120, 70}, {60, 90}};
  double worst = 0;
  double sumErr = 0;
  int n = 0;
  for (const auto& sh : shifts) {
    shiftBilinear(gA, gB, sh[0], sh[1]);  // gB(x, y) = gA(x − sx, y − sy)
    for (const auto& c : centres) {
      Patch p;
      REQUIRE(p.extract(gA.view(), c[0], c[1]) == Status::kOk);
      PatchMatch<S> m;
      const Vec2<S> h(S(c[0] + sh[0] + 0.8), S(c[1] + sh[1] - 0.6));  // prediction off by ~1 px
      REQUIRE(activeSearch(p, gB.view(), h, cov<S>(6, 1, 5), ActiveSearchParams<S>{}, m) ==
              Status::kOk);
      REQUIRE(m.outcome == MatchOutcome::kMatched);
      const double ex = double(m.z.x()) - (c[0] + sh[0]);
      const double ey = double(m.z.y()) - (c[1] + sh[1]);
      const double e = std::sqrt(ex * ex + ey * ey);
      worst = std::fmax(worst, e);
      sumErr += e;
      ++n;
      CHECK(e < 0.15);
    }
  }
  MESSAGE("sub-pixel error over " << n << " searches: mean " << sumErr / n << " px, worst "
                                  << worst << " px");
  CHECK(sumErr / n < 0.1);
}

TEST_CASE_TEMPLATE("active search scans exactly the ellipse inside the box", S, float, double) {
  renderTexture(gA, W, H, 5u);
  Patch p;
  REQUIRE(p.extract(gA.view(), 70, 55) == Status::kOk);
  struct Case {
    double hx, hy, a, b, c, gate, n_sigma;
  };
  const Case cases[] = {
      {70.0, 55.0, 4, 0, 4, 5.991, 3},       // circle on a pixel centre
      {70.3, 55.7, 9, 2, 6, 5.991, 3},       // tilted ellipse
      {50.5, 40.5, 25, 20, 25, 5.991, 3},    // strongly correlated, thin diagonal
      {80.2, 60.9, 16, -6, 9, 9.21, 3},      // 99 % gate
      {70.0, 55.0, 30, 0, 30, 5.991, 1},     // box cuts the ellipse (n_sigma² < gate)
      {7.0, 6.0, 20, 3, 10, 5.991, 3},       // at the image corner: cut to where a patch fits
      {155.0, 116.0, 20, 3, 10, 5.991, 3},   // other corner
      {100.0, 30.0, 0.2, 0, 0.2, 5.991, 3},  // tiny: only a few pixels
      {80.0, 60.0, 1, 0, 300, 5.991, 3},     // tall: more rows (85) than the span cache holds
  };
  for (const Case& k : cases) {
    ActiveSearchParams<S> params;
    params.chi2_gate = S(k.gate);
    params.n_sigma = S(k.n_sigma);
    params.max_search_area_px = S(100000);
    params.tau_ncc = -1.0f;  // count every pixel as a candidate match
    PatchMatch<S> m;
    REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(k.hx), S(k.hy)), cov<S>(k.a, k.b, k.c), params,
                         m) == Status::kOk);
    Eigen::Matrix2d Si;
    Si << double(S(k.a)), double(S(k.b)), double(S(k.b)), double(S(k.c));
    const int expected =
        bruteForceRegion(gA.view(), double(S(k.hx)), double(S(k.hy)), Si, double(S(k.gate)), double(S(k.n_sigma)));
    CAPTURE(k.hx);
    CAPTURE(k.a);
    CHECK(m.region_pixels == expected);
    CHECK(m.evaluated == expected);
    if (expected > 0) CHECK(m.outcome == MatchOutcome::kMatched);
    const double area = 3.14159265358979 * k.gate * std::sqrt(Si.determinant());
    CHECK(double(m.ellipse_area_px) == doctest::Approx(area).epsilon(1e-4));
  }
}

TEST_CASE_TEMPLATE("active search ignores a better decoy outside the gate", S, float, double) {
  renderTexture(gA, W, H, 8u);
  renderTexture(gB, W, H, 99u);  // the feature's texture, unrelated to the scene
  Patch p;
  REQUIRE(p.extract(gB.view(), 40, 40) == Status::kOk);
  // S_i strongly correlated: the gate is a thin ellipse along the diagonal.
  const Mat2<S> Si = cov<S>(25, 20, 25);
  const int hx = 80;
  const int hy = 60;
  // True match inside the gate, slightly degraded; exact copy (a better
  // score) outside the gate but inside the n_sigma box.
  pastePatch(gA, p, hx + 5, hy + 5, 6);  // d^T S^-1 d = 1.1
  pastePatch(gA, p, hx + 6, hy - 6, 0);  // d^T S^-1 d = 14.4 > 5.991, |d| <= 15
  ActiveSearchParams<S> params;
  PatchMatch<S> m;
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(hx), S(hy)), Si, params, m) == Status::kOk);
  REQUIRE(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == hx + 5);
  CHECK(m.peak_y_px == hy + 5);
  CHECK(m.score < 0.999f);

  // Control: with a gate wide enough to contain it, the decoy wins.
  params.chi2_gate = S(20);
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(hx), S(hy)), Si, params, m) == Status::kOk);
  REQUIRE(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == hx + 6);
  CHECK(m.peak_y_px == hy - 6);
  CHECK(m.score == doctest::Approx(1.0f).epsilon(1e-6));
}

TEST_CASE_TEMPLATE("active search scans large regions coarse-to-fine and refuses only past the largest stride", S, float, double) {
  renderTexture(gA, W, H, 4u);
  Patch p;
  REQUIRE(p.extract(gA.view(), 70, 55) == Status::kOk);
  ActiveSearchParams<S> params;
  params.max_search_area_px = S(1000);
  constexpr int kS = ActiveSearchParams<S>::kMaxStride;
  const int bound = 1000 + ActiveSearchParams<S>::kCoarseKept * (kS + 1) * (kS + 1);
  PatchMatch<S> m;
  // pi 5.991 400 = 7528 px² > 1000, the prediction 9 px off the patch:
  // searched on a lattice, then at full resolution, and the exact pixel found.
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(79), S(51)), cov<S>(400, 0, 400), params, m) ==
          Status::kOk);
  CHECK(double(m.ellipse_area_px) > 1000.0);
  CHECK(m.region_pixels > 1000);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_x_px == 70);
  CHECK(m.peak_y_px == 55);
  CHECK(m.evaluated > 0);
  CHECK(m.evaluated <= bound);
  CHECK(m.evaluated < m.region_pixels);
  // Just under the limit it is scanned whole.
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(70), S(55)), cov<S>(25, 0, 25), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.evaluated == m.region_pixels);
  CHECK(m.evaluated <= 1000);
  // A thin ellipse: area pi 5.991 5 = 94 px², but a whole column of ~100
  // lattice pixels: over the limit by the pixel count, so coarse-to-fine.
  params.max_search_area_px = S(50);
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(70), S(55)), cov<S>(0.01, 0, 2500), params, m) ==
          Status::kOk);
  CHECK(double(m.ellipse_area_px) < 100.0);
  CHECK(m.region_pixels > 50);
  CHECK(m.outcome == MatchOutcome::kMatched);
  CHECK(m.peak_y_px == 55);
  CHECK(m.evaluated < m.region_pixels);
  // Past kMaxStride² times the limit: refused before any ZNCC.
  params.max_search_area_px = S(10);
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(70), S(55)), cov<S>(400, 0, 400), params, m) ==
          Status::kOk);
  CHECK(double(m.ellipse_area_px) > double(kS * kS) * 10.0);
  CHECK(m.outcome == MatchOutcome::kAreaTooLarge);
  CHECK(m.evaluated == 0);
}

TEST_CASE_TEMPLATE("coarse-to-fine finds what the whole scan finds among look-alikes", S, float,
                   double) {
  // The independent reference is the same ellipse scanned pixel by pixel.
  // Each trial hides the feature at a random pixel of a large ellipse (off
  // the lattice, as a real peak is) beside six noisy copies of it (ZNCC
  // ~0.9: a dashed tape, a checkerboard), on a smooth texture where many
  // unrelated windows score 0.85-0.9 too; the lattice must keep the true
  // peak among its best and the refinement must find it. Measured: the
  // earlier lattice (full-resolution score, 3 kept, ± s − 1) agrees in 13 of
  // the 40 trials, a full-resolution score with 16 kept in 23, this one (half
  // resolution, 16 kept, ± s/2) in 28; 64 kept would give 34. The misses
  // are windows of the smooth texture, not the copies.
  renderTexture(gB, W, H, 99u);
  Patch p;
  REQUIRE(p.extract(gB.view(), 40, 40) == Status::kOk);
  const Mat2<S> Si = cov<S>(30 * 30, 0, 22 * 22);  // pi 5.991 660 = 12 400 px²
  ActiveSearchParams<S> coarse;
  coarse.max_search_area_px = S(900);  // stride ~4
  ActiveSearchParams<S> whole;
  whole.max_search_area_px = S(1e6);
  std::uint32_t rng = 12345u;
  auto below = [&rng](int n) {
    rng = rng * 1664525u + 1013904223u;
    return int((rng >> 8) % std::uint32_t(n));
  };
  constexpr int kTrials = 40;
  int same = 0;
  for (int t = 0; t < kTrials; ++t) {
    renderTexture(gA, W, H, 500u + std::uint32_t(t));
    const int hx = 80, hy = 60;
    for (int d = 0; d < 6; ++d) {
      const int dx = hx - 40 + below(80), dy = hy - 30 + below(60);
      pasteNoisy(gA, p, dx, dy, 40, rng);
    }
    const int tx = hx - 35 + below(70), ty = hy - 25 + below(50);
    pastePatch(gA, p, tx, ty, 0);
    PatchMatch<S> a, b;
    REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(hx), S(hy)), Si, whole, a) == Status::kOk);
    REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(hx), S(hy)), Si, coarse, b) == Status::kOk);
    REQUIRE(a.evaluated == a.region_pixels);
    CHECK(b.evaluated < b.region_pixels / 4);
    if (a.outcome == MatchOutcome::kMatched && b.outcome == MatchOutcome::kMatched &&
        a.peak_x_px == b.peak_x_px && a.peak_y_px == b.peak_y_px)
      ++same;
  }
  MESSAGE("coarse-to-fine = whole scan in " << same << " of " << kTrials << " trials");
  CHECK(same >= 26);
}

TEST_CASE_TEMPLATE("active search: no match, off-image and flat regions", S, float, double) {
  renderTexture(gA, W, H, 4u);
  renderTexture(gB, W, H, 77u);
  Patch p;
  REQUIRE(p.extract(gA.view(), 70, 55) == Status::kOk);
  ActiveSearchParams<S> params;
  params.tau_ncc = 0.95f;
  PatchMatch<S> m;
  REQUIRE(activeSearch(p, gB.view(), Vec2<S>(S(70), S(55)), cov<S>(4, 0, 4), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.evaluated > 0);
  CHECK(m.score < 0.95f);
  CHECK(m.score >= -1.0f);

  // Far off the image (and huge): nothing to evaluate, no overflow.
  const S big = std::numeric_limits<S>::max() / S(4);
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(S(-500), S(1e7)), cov<S>(4, 0, 4), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.evaluated == 0);
  REQUIRE(activeSearch(p, gA.view(), Vec2<S>(big, -big), cov<S>(4, 0, 4), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.evaluated == 0);

  // A flat image: every window scores kZnccNoScore, no match, no NaN.
  gB.fill(200);
  REQUIRE(activeSearch(p, gB.view(), Vec2<S>(S(70), S(55)), cov<S>(4, 0, 4), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
  CHECK(m.evaluated > 0);
  CHECK(m.score == kZnccNoScore);
  // A flat stored patch never matches, even with the loosest threshold.
  Patch flat;
  REQUIRE(flat.extract(gB.view(), 70, 55) == Status::kOk);
  params.tau_ncc = -1.0f;
  REQUIRE(activeSearch(flat, gA.view(), Vec2<S>(S(70), S(55)), cov<S>(4, 0, 4), params, m) ==
          Status::kOk);
  CHECK(m.outcome == MatchOutcome::kNoMatch);
}

TEST_CASE_TEMPLATE("active search bad input gives a status and a reset result", S, float, double) {
  renderTexture(gA, W, H, 4u);
  Patch p;
  REQUIRE(p.extract(gA.view(), 70, 55) == Status::kOk);
  const ActiveSearchParams<S> params;
  const Vec2<S> h(S(70), S(55));
  const Mat2<S> Si = cov<S>(4, 0, 4);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  PatchMatch<S> m;
  auto dirty = [&] {
    m.outcome = MatchOutcome::kMatched;
    m.evaluated = 99;
  };
  auto isReset = [&] { return m.outcome == MatchOutcome::kNoMatch && m.evaluated == 0; };

  GreyImageView bad = gA.view();
  bad.data = nullptr;
  dirty();
  CHECK(activeSearch(p, bad, h, Si, params, m) == Status::kInvalidArgument);
  CHECK(isReset());
  bad = gA.view();
  bad.width = 0;
  CHECK(activeSearch(p, bad, h, Si, params, m) == Status::kInvalidArgument);
  bad = gA.view();
  bad.height = 0;
  CHECK(activeSearch(p, bad, h, Si, params, m) == Status::kInvalidArgument);
  bad = gA.view();
  bad.stride = bad.width - 1;
  CHECK(activeSearch(p, bad, h, Si, params, m) == Status::kInvalidArgument);
  CHECK(activeSearch(Patch{}, gA.view(), h, Si, params, m) == Status::kInvalidArgument);

  dirty();
  CHECK(activeSearch(p, gA.view(), Vec2<S>(nan, S(55)), Si, params, m) == Status::kNonFinite);
  CHECK(isReset());
  CHECK(activeSearch(p, gA.view(), Vec2<S>(S(70), inf), Si, params, m) == Status::kNonFinite);
  CHECK(activeSearch(p, gA.view(), h, cov<S>(4, double(nan), 4), params, m) == Status::kNonFinite);

  dirty();
  CHECK(activeSearch(p, gA.view(), h, cov<S>(1, 2, 1), params, m) == Status::kNotPositiveDefinite);
  CHECK(isReset());
  CHECK(activeSearch(p, gA.view(), h, cov<S>(-1, 0, 1), params, m) ==
        Status::kNotPositiveDefinite);
  CHECK(activeSearch(p, gA.view(), h, cov<S>(1, 0, -1), params, m) ==
        Status::kNotPositiveDefinite);
  CHECK(activeSearch(p, gA.view(), h, cov<S>(0, 0, 0), params, m) == Status::kNotPositiveDefinite);
  CHECK(activeSearch(p, gA.view(), h, cov<S>(1, 1, 1), params, m) == Status::kNotPositiveDefinite);

  ActiveSearchParams<S> bp = params;
  bp.chi2_gate = S(0);
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.n_sigma = S(-1);
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.max_search_area_px = S(0);
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.tau_ncc = 1.5f;
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kInvalidArgument);
  bp = params;
  bp.chi2_gate = nan;
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kNonFinite);
  bp = params;
  bp.tau_ncc = std::numeric_limits<float>::quiet_NaN();
  CHECK(activeSearch(p, gA.view(), h, Si, bp, m) == Status::kNonFinite);
}

TEST_CASE("active search cost of a typical ellipse (printed, not asserted)") {
  renderTexture(gA, W, H, 21u);
  renderTexture(gB, W, H, 21u, 1.4, -0.6);
  Patch p;
  REQUIRE(p.extract(gA.view(), 80, 60) == Status::kOk);
  const Mat2<float> Si = cov<float>(9, 2, 6);  // sigma ~3 px / 2.4 px: a few hundred px² ellipse
  const ActiveSearchParams<float> params;
  PatchMatch<float> m;
  constexpr int kRuns = 2000;
  int matched = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRuns; ++i) {
    const Vec2<float> h(81.0f + 0.001f * float(i % 7), 59.6f);
    if (activeSearch(p, gB.view(), h, Si, params, m) == Status::kOk &&
        m.outcome == MatchOutcome::kMatched)
      ++matched;
  }
  const auto t1 = std::chrono::steady_clock::now();
  const double us = std::chrono::duration<double, std::micro>(t1 - t0).count() / kRuns;
  MESSAGE("active search, S_i = [9 2; 2 6], gate 5.991: ellipse " << m.ellipse_area_px << " px², "
          << m.evaluated << " ZNCC evaluations, " << us << " us per search, "
          << 1000.0 * us / m.evaluated << " ns per evaluation");
  CHECK(matched == kRuns);
}
