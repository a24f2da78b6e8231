// The full-resolution ZNCC scan of a region of rows (candidate tracking's
// window, active search's ellipse and its refined cells), with Σb and Σb²
// kept as column sums from one row to the next.
// Private: callers have already checked the view, the patch and the bounds.
#pragma once

#include <algorithm>
#include <cstdint>

#include "frontend/zncc_kernel.hpp"

namespace didslam::frontend::detail {

/// Image columns a region scan can keep column sums for: a region up to
/// kMaxScanColumns − (P − 1) − 2 (kZnccBlock − 1) windows wide (103 with the
/// 11-pixel patch; candidate tracking's widest window is 65). A wider one is
/// scanned row by row by scanRow(), with the same result.
inline constexpr int kMaxScanColumns = 128;

/// Scans the windows centred on (x, y) for y in [y0, y1] and x in the row's
/// span [x0, x1] (span(y, x0, x1); empty when x0 > x1), every span inside
/// columns [xa, xb] and every window inside the image, in raster order
/// into `best`; returns how many windows were scored.
///
/// The scores are scanRow()'s bit for bit, so is the winner (the same
/// windows in the same order, strict '>' on ties). What differs is the
/// work: a window's Σb and Σb² (SPEC §4) do not depend on the patch, and
/// the P image rows under row y are those under row y − 1 but one, so the
/// scan keeps each column's sum of pixels and of squares over those rows,
/// adds the row that enters and drops the row that leaves, and reads a
/// window's two sums off P column sums. Only Σab is formed per block of
/// windows (znccBlockCross). All exact integer sums.
template <typename Span>
inline int scanRegion(const Patch& patch, const GreyImageView& image, int y0, int y1, int xa,
                      int xb, const Span& span, ScanBest& best) {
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
  if (columns > kMaxScanColumns || xMax - H + 1 < N) {
    // Too wide to keep, or an image narrower than a block: row by row.
    for (int y = y0; y <= y1; ++y) {
      int x0, x1;
      span(y, x0, x1);
      if (x1 < x0) continue;
      scanRow(patch, image, y, x0, x1, best);
      evaluated += x1 - x0 + 1;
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
    span(y, x0, x1);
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
