// Patch extraction bounds and ZNCC: identity, gain/offset invariance,
// unrelated texture, flat patches and windows, bad input; the half-resolution
// score of the coarse lattice against a direct computation.
#include <didslam/patch.hpp>
#include <didslam/zncc.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>

#include "frontend/frontend_images.hpp"
#include "frontend/coarse_zncc.hpp"
#include "frontend/region_scan.hpp"
#include "frontend/zncc_kernel.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {
TestImage gA;
TestImage gB;
constexpr int H = Patch::kHalf;
}  // namespace

TEST_CASE("patch extraction copies the window and checks its bounds") {
  renderTexture(gA, 64, 48, 7u);
  const GreyImageView v = gA.view();
  Patch p;
  CHECK_FALSE(p.valid());
  REQUIRE(p.extract(v, 20, 17) == Status::kOk);
  CHECK(p.valid());
  for (int r = 0; r < Patch::kSize; ++r)
    for (int c = 0; c < Patch::kSize; ++c)
      CHECK(p.pixels()[r * Patch::kSize + c] == gA.at(20 - H + c, 17 - H + r));

  // The first and last centres at which a patch fits, and one beyond each.
  CHECK(p.extract(v, H, H) == Status::kOk);
  CHECK(p.extract(v, v.width - 1 - H, v.height - 1 - H) == Status::kOk);
  const std::uint8_t before = p.pixels()[0];
  CHECK(p.extract(v, H - 1, 20) == Status::kOutsideImage);
  CHECK(p.extract(v, 20, H - 1) == Status::kOutsideImage);
  CHECK(p.extract(v, v.width - H, 20) == Status::kOutsideImage);
  CHECK(p.extract(v, 20, v.height - H) == Status::kOutsideImage);
  CHECK(p.extract(v, -100000, 1 << 30) == Status::kOutsideImage);
  CHECK(p.pixels()[0] == before);  // unchanged on failure
  CHECK(patchFits(v, H, H));
  CHECK_FALSE(patchFits(v, H - 1, H));
}

TEST_CASE("patch extraction rejects invalid views") {
  renderTexture(gA, 64, 48, 7u);
  Patch p;
  GreyImageView bad = gA.view();
  bad.data = nullptr;
  CHECK(p.extract(bad, 20, 20) == Status::kInvalidArgument);
  bad = gA.view();
  bad.width = 0;
  CHECK(p.extract(bad, 20, 20) == Status::kInvalidArgument);
  bad = gA.view();
  bad.height = -3;
  CHECK(p.extract(bad, 20, 20) == Status::kInvalidArgument);
  bad = gA.view();
  bad.stride = bad.width - 1;
  CHECK(p.extract(bad, 20, 20) == Status::kInvalidArgument);
  CHECK_FALSE(p.valid());
  CHECK(p.assign(nullptr) == Status::kInvalidArgument);
  // A view too small to hold a patch: every centre is outside.
  GreyImageView tiny = gA.view();
  tiny.width = Patch::kSize - 1;
  CHECK(p.extract(tiny, H, H) == Status::kOutsideImage);
}

TEST_CASE("ZNCC is 1 for identical texture and invariant to gain and offset") {
  renderTexture(gA, 96, 64, 11u);
  Patch p;
  REQUIRE(p.extract(gA.view(), 40, 30) == Status::kOk);
  float s = 0;
  REQUIRE(zncc(p, gA.view(), 40, 30, s) == Status::kOk);
  CHECK(s == doctest::Approx(1.0f).epsilon(1e-6));
  Patch q;
  REQUIRE(q.extract(gA.view(), 40, 30) == Status::kOk);
  REQUIRE(zncc(p, q, s) == Status::kOk);
  CHECK(s == doctest::Approx(1.0f).epsilon(1e-6));

  // Exact affine change (values stay integers): score exactly 1 up to float.
  gB.resize(gA.width, gA.height);
  for (int y = 0; y < gA.height; ++y)
    for (int x = 0; x < gA.width; ++x) gA.at(x, y) = std::uint8_t(gA.at(x, y) / 2);  // ≤ 127
  REQUIRE(p.extract(gA.view(), 40, 30) == Status::kOk);
  for (int y = 0; y < gA.height; ++y)
    for (int x = 0; x < gA.width; ++x) gB.at(x, y) = std::uint8_t(2 * gA.at(x, y) + 1);
  REQUIRE(zncc(p, gB.view(), 40, 30, s) == Status::kOk);
  CHECK(s == doctest::Approx(1.0f).epsilon(1e-6));
  for (int y = 0; y < gA.height; ++y)
    for (int x = 0; x < gA.width; ++x) gB.at(x, y) = std::uint8_t(gA.at(x, y) + 100);
  REQUIRE(zncc(p, gB.view(), 40, 30, s) == Status::kOk);
  CHECK(s == doctest::Approx(1.0f).epsilon(1e-6));

  // A rounded gain and offset change: still ≈ 1.
  for (int y = 0; y < gA.height; ++y)
    for (int x = 0; x < gA.width; ++x)
      gB.at(x, y) = toGrey(0.7 * gA.at(x, y) + 60.3);
  REQUIRE(zncc(p, gB.view(), 40, 30, s) == Status::kOk);
  CHECK(s > 0.995f);
  CHECK(s <= 1.0f);

  // Inverted texture correlates to −1.
  for (int y = 0; y < gA.height; ++y)
    for (int x = 0; x < gA.width; ++x) gB.at(x, y) = std::uint8_t(255 - gA.at(x, y));
  REQUIRE(zncc(p, gB.view(), 40, 30, s) == Status::kOk);
  CHECK(s == doctest::Approx(-1.0f).epsilon(1e-6));
}

TEST_CASE("ZNCC of unrelated texture is near 0") {
  renderWhiteNoise(gA, 128, 96, 1u);
  renderWhiteNoise(gB, 128, 96, 2u);
  double sumAbs = 0;
  double sum = 0;
  float worst = 0;
  int n = 0;
  for (int y = H; y < gA.height - H; y += 7) {
    for (int x = H; x < gA.width - H; x += 7) {
      Patch p;
      REQUIRE(p.extract(gA.view(), x, y) == Status::kOk);
      float s = 0;
      REQUIRE(zncc(p, gB.view(), x, y, s) == Status::kOk);
      sumAbs += std::fabs(s);
      sum += s;
      worst = std::fmax(worst, std::fabs(s));
      ++n;
    }
  }
  // Independent windows of n = P² pixels: sd ≈ 1/P ≈ 0.09.
  MESSAGE("unrelated texture: mean |zncc| " << sumAbs / n << ", mean " << sum / n << ", worst "
                                            << worst << " over " << n);
  CHECK(sumAbs / n < 0.15);
  CHECK(std::fabs(sum / n) < 0.05);
  CHECK(worst < 0.5f);
}

TEST_CASE("a flat patch or a flat window scores as no match, never NaN") {
  gA.resize(64, 48);
  gA.fill(128);
  Patch flat;
  REQUIRE(flat.extract(gA.view(), 20, 20) == Status::kOk);
  CHECK(flat.flat());
  CHECK(flat.energy() == 0);
  renderTexture(gB, 64, 48, 3u);
  float s = 0;
  REQUIRE(zncc(flat, gB.view(), 20, 20, s) == Status::kOk);
  CHECK(s == kZnccNoScore);
  CHECK_FALSE(std::isnan(s));

  Patch textured;
  REQUIRE(textured.extract(gB.view(), 20, 20) == Status::kOk);
  CHECK_FALSE(textured.flat());
  REQUIRE(zncc(textured, gA.view(), 20, 20, s) == Status::kOk);
  CHECK(s == kZnccNoScore);
  REQUIRE(zncc(flat, flat, s) == Status::kOk);
  CHECK(s == kZnccNoScore);
  // Saturated white and black are flat too.
  gA.fill(255);
  REQUIRE(zncc(textured, gA.view(), 20, 20, s) == Status::kOk);
  CHECK(s == kZnccNoScore);
}

TEST_CASE("ZNCC bad input gives a status") {
  renderTexture(gA, 64, 48, 5u);
  Patch p;
  float s = 0.5f;
  CHECK(zncc(p, gA.view(), 20, 20, s) == Status::kInvalidArgument);  // never extracted
  CHECK(s == kZnccNoScore);
  REQUIRE(p.extract(gA.view(), 20, 20) == Status::kOk);
  GreyImageView bad = gA.view();
  bad.data = nullptr;
  CHECK(zncc(p, bad, 20, 20, s) == Status::kInvalidArgument);
  bad = gA.view();
  bad.stride = 3;
  CHECK(zncc(p, bad, 20, 20, s) == Status::kInvalidArgument);
  CHECK(zncc(p, gA.view(), 2, 20, s) == Status::kOutsideImage);
  CHECK(zncc(p, gA.view(), 20, 47, s) == Status::kOutsideImage);
  Patch never;
  CHECK(zncc(p, never, s) == Status::kInvalidArgument);
}

TEST_CASE("the blocked ZNCC kernel gives the scalar kernel's scores bit for bit") {
  using frontend::detail::kZnccBlock;
  renderTexture(gA, 96, 64, 13u);
  renderTexture(gB, 96, 64, 13u, 0.4, 1.7);
  Patch p;
  REQUIRE(p.extract(gA.view(), 40, 30) == Status::kOk);
  const GreyImageView v = gB.view();
  int compared = 0;
  // Every run length at every start, up to the last window that fits (the
  // runs near the right edge come from a block shifted left).
  for (int y = H; y < v.height - H; y += 3) {
    for (int xs = H; xs < v.width - H; ++xs) {
      for (int len = 1; len <= kZnccBlock && xs + len - 1 < v.width - H; len += 3) {
        float run[kZnccBlock];
        frontend::detail::scoreRun(p, v, y, xs, xs + len - 1, run);
        for (int k = 0; k < len; ++k) {
          const float one = frontend::detail::znccAt(p, v.row(y - H) + (xs + k - H), v.stride);
          CHECK(run[k] == one);
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 10000);
  // An image narrower than a block: the one-window fallback.
  GreyImageView narrow = v;
  narrow.width = Patch::kSize + kZnccBlock - 2;
  float run[kZnccBlock];
  frontend::detail::scoreRun(p, narrow, 20, H, H + 2, run);
  for (int k = 0; k < 3; ++k)
    CHECK(run[k] == frontend::detail::znccAt(p, narrow.row(20 - H) + k, narrow.stride));
}

namespace {

// The three sums of one window, the definition (SPEC §4) written out.
void directSums(const Patch& p, const std::uint8_t* topLeft, int stride, std::int32_t& sb,
                std::int32_t& sbb, std::int32_t& sab) {
  sb = sbb = sab = 0;
  for (int r = 0; r < Patch::kSize; ++r) {
    for (int c = 0; c < Patch::kSize; ++c) {
      const std::int32_t a = p.pixels()[r * Patch::kSize + c];
      const std::int32_t b = topLeft[r * stride + c];
      sb += b;
      sbb += b * b;
      sab += a * b;
    }
  }
}

// Image content for the kernel comparison: texture, white noise, saturated
// white or black, and a 0/255 checkerboard (the largest Σb² and Σab).
std::uint8_t pixelOf(int pattern, int x, int y) {
  switch (pattern) {
    case 0: return toGrey(texture(x, y, 31u));
    case 1: return std::uint8_t(hash3(x, y, 77u) >> 24);
    case 2: return 255;
    case 3: return 0;
    default: return ((x + y) & 1) ? 255 : 0;
  }
}

// The image lies at the very end of this buffer with no padding after its
// last row, so a kernel reading one byte past the last window it was given
// leaves the buffer (ASan builds report it).
constexpr int kTightBytes = 80 * 40;
std::uint8_t gTight[kTightBytes];

}  // namespace

TEST_CASE("every block kernel, and the split window and cross sums, give the direct window sums, at the image border too") {
  using frontend::detail::BlockSums;
  using frontend::detail::kZnccBlock;
  constexpr int P = Patch::kSize;
  // Widths: exactly one block of windows, one more, odd ones; stride equal
  // to the width (rows packed) or longer.
  const int widths[] = {P + kZnccBlock - 1, P + kZnccBlock, 2 * P + 5, 3 * P + 4};
  int blocks = 0;
  int runs = 0;
  int split = 0;
  for (int pattern = 0; pattern < 5; ++pattern) {
    for (const int w : widths) {
      for (const int pad : {0, 3}) {
        const int stride = w + pad;
        const int h = P + 2;
        REQUIRE(stride * h <= kTightBytes);
        std::uint8_t* data = gTight + kTightBytes - stride * h;
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < stride; ++x) data[y * stride + x] = pixelOf(pattern, x, y);
        const GreyImageView v{data, w, h, stride};
        // Patches: textured, saturated (flat: no score, the sums still
        // compare) and the inverse checkerboard (the largest |Σab| spread).
        std::uint8_t pix[Patch::kPixels];
        for (int patchKind = 0; patchKind < 3; ++patchKind) {
          for (int i = 0; i < Patch::kPixels; ++i) {
            const int x = i % P;
            const int y = i / P;
            pix[i] = patchKind == 0   ? toGrey(texture(x + 3, y + 5, 13u))
                     : patchKind == 1 ? std::uint8_t(255)
                                      : std::uint8_t(((x + y) & 1) ? 0 : 255);
          }
          Patch p;
          REQUIRE(p.assign(pix) == Status::kOk);
          // Every block that fits, up to the one ending on the last column.
          for (int y = H; y < h - H; ++y) {
            for (int xs = H; xs + kZnccBlock - 1 <= w - 1 - H; ++xs) {
              const std::uint8_t* topLeft = v.row(y - H) + (xs - H);
              // The dispatched kernel (SSE2 on x86, the column sums
              // elsewhere), the column sums themselves (with SMLAD where
              // the target has it) and the direct portable one.
              BlockSums fast, columns, portable;
              frontend::detail::znccBlockSums(p, topLeft, v.stride, fast);
              frontend::detail::znccBlockSumsColumns(p, topLeft, v.stride, columns);
              frontend::detail::znccBlockSumsPortable(p, topLeft, v.stride, portable);
              for (int k = 0; k < kZnccBlock; ++k) {
                std::int32_t sb, sbb, sab;
                directSums(p, topLeft + k, v.stride, sb, sbb, sab);
                CHECK(fast.sb[k] == sb);
                CHECK(fast.sbb[k] == sbb);
                CHECK(fast.sab[k] == sab);
                CHECK(columns.sb[k] == sb);
                CHECK(columns.sbb[k] == sbb);
                CHECK(columns.sab[k] == sab);
                CHECK(portable.sb[k] == sb);
                CHECK(portable.sbb[k] == sbb);
                CHECK(portable.sab[k] == sab);
              }
              ++blocks;
            }
            // The split sums relocalisation's pairing keeps (windowSums once
            // per window, crossSum per patch) at every window, the last
            // column's too: the same integers, so the same score bit for bit.
            for (int x = H; x <= w - 1 - H; ++x) {
              const std::uint8_t* topLeft = v.row(y - H) + (x - H);
              std::int32_t sb, sbb, sab;
              directSums(p, topLeft, v.stride, sb, sbb, sab);
              const frontend::detail::WindowSums ws =
                  frontend::detail::windowSums(topLeft, v.stride);
              const std::int32_t cross = frontend::detail::crossSum(p, topLeft, v.stride);
              CHECK(ws.sb == sb);
              CHECK(ws.sbb == sbb);
              CHECK(cross == sab);
              CHECK(frontend::detail::znccFromSums(p, ws.sb, ws.sbb, cross) ==
                    frontend::detail::znccAt(p, topLeft, v.stride));
              ++split;
            }
            // Runs of every length from every start, the last ones shorter
            // than a block and ending on the last window that fits.
            for (int xs = H; xs <= w - 1 - H; ++xs) {
              for (int xe = xs; xe < xs + kZnccBlock && xe <= w - 1 - H; ++xe) {
                float run[kZnccBlock];
                frontend::detail::scoreRun(p, v, y, xs, xe, run);
                for (int x = xs; x <= xe; ++x)
                  CHECK(run[x - xs] ==
                        frontend::detail::znccAt(p, v.row(y - H) + (x - H), v.stride));
                ++runs;
              }
            }
          }
        }
      }
    }
  }
  CHECK(blocks > 500);
  CHECK(runs > 500);
  CHECK(split > 500);
}

namespace {

// Wider than a region scan keeps column sums for (its fallback), the image
// again at the very end of the buffer.
constexpr int kWideW = 180;
constexpr int kWideH = 40;
std::uint8_t gWide[kWideW * kWideH];

}  // namespace

TEST_CASE("a region scan finds what a raster scan of single windows finds") {
  using frontend::detail::ScanBest;
  const GreyImageView v{gWide, kWideW, kWideH, kWideW};
  // Regions: a rectangle, a slanted ellipse-like band with empty rows, one
  // against the right edge down to the last row (blocks shifted left; the
  // image ends the buffer, so a read past it leaves it), one against the
  // left, and one too wide for the column sums (row pieces), slanted too.
  struct Region {
    int y0, y1, xa, xb;
    int slant;  // 0: every row [xa, xb]; else rows narrowed and shifted with y
  };
  constexpr int yLo = H;
  constexpr int yHi = kWideH - 1 - H;
  constexpr int xHi = kWideW - 1 - H;
  const Region regions[] = {{yLo, yHi, 40, 100, 0},     {yLo + 1, yHi - 1, 30, 95, 3},
                            {yLo, yHi, xHi - 40, xHi, 0}, {yLo, yHi, H, H + 20, 2},
                            {yLo + 2, yHi, H, xHi, 2},    {yLo + 3, yLo + 6, H, xHi, 0}};
  int ties = 0;
  for (int pattern = 0; pattern < 5; ++pattern) {
    for (int y = 0; y < kWideH; ++y)
      for (int x = 0; x < kWideW; ++x) gWide[y * kWideW + x] = pixelOf(pattern, x, y);
    // Patches: one cut from the image (a clear peak), and the checkerboard
    // (on pattern 4 every other window has the same best score: the first
    // in raster order must win).
    for (int patchKind = 0; patchKind < 2; ++patchKind) {
      Patch p;
      if (patchKind == 0) {
        REQUIRE(p.extract(v, 67, 19) == Status::kOk);
      } else {
        std::uint8_t pix[Patch::kPixels];
        for (int i = 0; i < Patch::kPixels; ++i)
          pix[i] = std::uint8_t((((i % Patch::kSize) + (i / Patch::kSize)) & 1) ? 255 : 0);
        REQUIRE(p.assign(pix) == Status::kOk);
      }
      for (const Region& g : regions) {
        const auto span = [&g](int y, int& x0, int& x1) {
          x0 = g.xa;
          x1 = g.xb;
          if (g.slant == 0) return;
          const int d = (y - g.y0) * g.slant;
          x0 = g.xa + d / 2;
          x1 = g.xb - (g.y1 - y) * g.slant / 3;
          if ((y % 7) == 3) x1 = x0 - 1;  // an empty row
        };
        ScanBest want;
        int wantEvaluated = 0;
        int atBest = 0;  // windows with the winning score
        for (int y = g.y0; y <= g.y1; ++y) {
          int x0, x1;
          span(y, x0, x1);
          for (int x = x0; x <= x1; ++x) {
            const float score = frontend::detail::znccAt(p, v.row(y - H) + (x - H), v.stride);
            ++wantEvaluated;
            if (score > want.score) {
              want = ScanBest{score, x, y};
              atBest = 1;
            } else if (score == want.score) {
              ++atBest;
            }
          }
        }
        if (atBest > 1 && want.score > 0.9f) ++ties;
        ScanBest got;
        const int evaluated =
            frontend::detail::scanRegion(p, v, g.y0, g.y1, g.xa, g.xb, span, got);
        CHECK(evaluated == wantEvaluated);
        CHECK(got.score == want.score);
        CHECK(got.x == want.x);
        CHECK(got.y == want.y);
      }
    }
  }
  CHECK(ties > 0);  // the tie rule was exercised
  // An image narrower than a block of windows (5 positions a row).
  constexpr int kNarrowW = Patch::kSize + 4;
  constexpr int kNarrowH = Patch::kSize + 9;
  const GreyImageView narrow{gWide + kWideW * kWideH - kNarrowW * kNarrowH, kNarrowW, kNarrowH,
                             kNarrowW};
  Patch p;
  REQUIRE(p.extract(narrow, H + 2, H + 4) == Status::kOk);
  ScanBest want;
  for (int y = H; y <= kNarrowH - 1 - H; ++y)
    for (int x = H; x <= kNarrowW - 1 - H; ++x) {
      const float score = frontend::detail::znccAt(p, narrow.row(y - H) + (x - H), narrow.stride);
      if (score > want.score) want = ScanBest{score, x, y};
    }
  ScanBest got;
  const auto all = [](int, int& x0, int& x1) {
    x0 = H;
    x1 = kNarrowW - 1 - H;
  };
  CHECK(frontend::detail::scanRegion(p, narrow, H, kNarrowH - 1 - H, H, kNarrowW - 1 - H, all,
                                     got) == 5 * 10);
  CHECK(got.score == want.score);
  CHECK(got.x == want.x);
  CHECK(got.y == want.y);
}

TEST_CASE("the half-resolution score is ZNCC over 2x2 block sums") {
  // Independent reference: the Q x Q block sums of patch and window formed
  // directly, ZNCC over them in double.
  renderTexture(gA, 64, 48, 21u);
  renderTexture(gB, 64, 48, 22u);
  Patch p;
  REQUIRE(p.extract(gB.view(), 30, 20) == Status::kOk);
  const frontend::detail::CoarsePatch coarse(p);
  constexpr int Q = Patch::kSize / 2;
  for (int y = H; y < 48 - H; y += 3) {
    for (int x = H; x < 64 - H; x += 5) {
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      for (int i = 0; i < Q; ++i)
        for (int j = 0; j < Q; ++j) {
          double a = 0, b = 0;
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) {
              a += p.pixels()[(2 * i + r) * Patch::kSize + 2 * j + c];
              b += gA.at(x - H + 2 * j + c, y - H + 2 * i + r);
            }
          sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
        }
      const double n = Q * Q;
      const double ref = (n * sab - sa * sb) / std::sqrt((n * saa - sa * sa) * (n * sbb - sb * sb));
      CHECK(double(coarse.score(gA.view(), x, y)) == doctest::Approx(ref).epsilon(1e-5));
    }
  }
  // The patch's own window scores 1; a flat window or patch no match.
  CHECK(coarse.score(gB.view(), 30, 20) == doctest::Approx(1.0f).epsilon(1e-6));
  static TestImage flat;  // 77 KB: not on the stack
  flat.resize(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) flat.at(x, y) = 90;
  CHECK(coarse.score(flat.view(), 16, 16) == kZnccNoScore);
  Patch f;
  REQUIRE(f.extract(flat.view(), 16, 16) == Status::kOk);
  CHECK(frontend::detail::CoarsePatch(f).score(gA.view(), 30, 20) == kZnccNoScore);
}
