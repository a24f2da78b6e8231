// The region scan of region_scan.hpp: candidate tracking's window, active
// search's ellipse and its refined cells, with Σb and Σb² kept as column
// sums from row to row.
#include "frontend/region_scan.hpp"

#include <algorithm>
#include <cstdint>

namespace didslam::frontend::detail {

int scanRegion(const Patch& patch, const GreyImageView& image, int y0, int y1, int xa, int xb,
               RowSpanFn span, const void* context, ScanBest& best) {
  constexpr int P = Patch::kSize;
  constexpr int H = Patch::kHalf;
  constexpr int N = kZnccBlock;
  int evaluated = 0;
  if (y1 < y0 || xb < xa) return 0;
  // A block at the right edge is shifted left to end on the last window
  // that fits (as scoreRun does), so its columns start up to N − 1 before
  // the region's; one at x reads up to N − 1 columns past x + H.
  const int xMax = image.width - 1 - H;
  const int cA = std::max(0, xa - H - (N - 1));
  const int cB = std::min(image.width - 1, xb + H + (N - 1));
  const int columns = cB - cA + 1;
  if (xMax - H + 1 < N) {
    // An image narrower than a block: one window at a time.
    for (int y = y0; y <= y1; ++y) {
      int x0, x1;
      span(context, y, x0, x1);
      for (int x = x0; x <= x1; ++x) {
        const float score = znccCentred(patch, image, x, y);
        if (score > best.score) best = ScanBest{score, x, y};
      }
      if (x1 >= x0) evaluated += x1 - x0 + 1;
    }
    return evaluated;
  }
  if (columns > kMaxScanColumns) {
    // Too wide to keep: each row in pieces that fit, left to right, so the
    // windows are still met in raster order.
    constexpr int kPiece = kMaxScanColumns - (P - 1) - 2 * (N - 1);
    for (int y = y0; y <= y1; ++y) {
      int x0, x1;
      span(context, y, x0, x1);
      for (int x = x0; x <= x1; x += kPiece) {
        const int xe = std::min(x + kPiece - 1, x1);
        const auto piece = [x, xe](int, int& px0, int& px1) {
          px0 = x;
          px1 = xe;
        };
        evaluated += scanRegion(patch, image, y, y, x, xe, piece, best);
      }
    }
    return evaluated;
  }
  // colB[c], colBB[c]: Σb and Σb² of image column cA + c over rows
  // y − H .. y + H (each at most P 255² < 2^31).
  std::int32_t colB[kMaxScanColumns];
  std::int32_t colBB[kMaxScanColumns];
  for (int c = 0; c < columns; ++c) colB[c] = colBB[c] = 0;
  for (int r = y0 - H; r <= y0 + H; ++r) {
    const std::uint8_t* row = image.row(r) + cA;
    for (int c = 0; c < columns; ++c) {
      const std::int32_t b = row[c];
      colB[c] += b;
      colBB[c] += b * b;
    }
  }
  const PatchPairs pairs(patch);
  for (int y = y0; y <= y1; ++y) {
    if (y > y0) {
      const std::uint8_t* enters = image.row(y + H) + cA;
      const std::uint8_t* leaves = image.row(y - H - 1) + cA;
      for (int c = 0; c < columns; ++c) {
        const std::int32_t in = enters[c];
        const std::int32_t out = leaves[c];
        colB[c] += in - out;
        colBB[c] += in * in - out * out;
      }
    }
    int x0, x1;
    span(context, y, x0, x1);
    if (x1 < x0) continue;
    evaluated += x1 - x0 + 1;
    const std::uint8_t* top = image.row(y - H);
    for (int x = x0; x <= x1; x += N) {
      const int xe = std::min(x + N - 1, x1);
      const int start = x + N - 1 > xMax ? xMax - N + 1 : x;
      BlockSums sums;
      znccBlockCross(pairs, top + (start - H), image.stride, sums.sab);
      // Window k covers columns start − H + k .. start + H + k.
      const int base = start - H - cA;
      std::int32_t sb = 0;
      std::int32_t sbb = 0;
      for (int c = 0; c < P; ++c) {
        sb += colB[base + c];
        sbb += colBB[base + c];
      }
      for (int k = 0; k < N; ++k) {
        if (k > 0) {
          sb += colB[base + k + P - 1] - colB[base + k - 1];
          sbb += colBB[base + k + P - 1] - colBB[base + k - 1];
        }
        sums.sb[k] = sb;
        sums.sbb[k] = sbb;
      }
      float scores[N];
      znccBlockScores(patch, sums, scores);
      for (int xk = x; xk <= xe; ++xk) {
        const float score = scores[xk - start];
        if (score > best.score) {
          best.score = score;
          best.x = xk;
          best.y = y;
        }
      }
    }
  }
  return evaluated;
}

}  // namespace didslam::frontend::detail
