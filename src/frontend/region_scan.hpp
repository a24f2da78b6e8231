// The full-resolution ZNCC scan of a region of rows (candidate tracking's
// window, active search's ellipse and its refined cells), with Σb and Σb²
// kept as column sums from one row to the next.
// Private: callers have already checked the view, the patch and the bounds.
#pragma once

#include <cstdint>

#include "frontend/zncc_kernel.hpp"

namespace didslam::frontend::detail {

/// Image columns a region scan can keep column sums for: a region up to
/// kMaxScanColumns − (P − 1) − 2 (kZnccBlock − 1) windows wide (104 with the
/// 11-pixel patch; candidate tracking's widest window is 65). A wider one is
/// scanned a row at a time in pieces that fit, with the same result.
inline constexpr int kMaxScanColumns = 128;
// The scan's stack (the column sums and PatchPairs: 8 P (P + 1) B on SSE2)
// and the pieces of a wide row are sized for patches up to 31 pixels.
static_assert(Patch::kSize <= 31, "the region scan is sized for patches of at most 31 pixels");
static_assert(kMaxScanColumns - (Patch::kSize - 1) - 2 * (kZnccBlock - 1) >= kZnccBlock,
              "a wide row's pieces must hold a block of windows");

/// A row's span for scanRegion(): [x0, x1] of row y (empty when x0 > x1).
using RowSpanFn = void (*)(const void* context, int y, int& x0, int& x1);

/// Scans the windows centred on (x, y) for y in [y0, y1] and x in the row's
/// span [x0, x1] (span(context, y, x0, x1); empty when x0 > x1), every span inside
/// columns [xa, xb] and every window inside the image, in raster order
/// into `best`; returns how many windows were scored.
///
/// The scores are single windows' (znccAt) bit for bit, so is the winner (the same
/// windows in the same order, strict '>' on ties). What differs is the
/// work: a window's Σb and Σb² (SPEC §4) do not depend on the patch, and
/// the P image rows under row y are those under row y − 1 but one, so the
/// scan keeps each column's sum of pixels and of squares over those rows,
/// adds the row that enters and drops the row that leaves, and reads a
/// window's two sums off P column sums. Only Σab is formed per block of
/// windows (znccBlockCross). All exact integer sums.
///
/// The span comes through a pointer so that the library holds one copy of
/// the scan (region_scan.cpp) whatever the caller: a call per row costs
/// nothing beside a row's blocks, and a microcontroller's image keeps one
/// scan, not one per caller.
int scanRegion(const Patch& patch, const GreyImageView& image, int y0, int y1, int xa, int xb,
               RowSpanFn span, const void* context, ScanBest& best);

/// The same with any callable span(y, x0, x1).
template <typename Span>
inline int scanRegion(const Patch& patch, const GreyImageView& image, int y0, int y1, int xa,
                      int xb, const Span& span, ScanBest& best) {
  const RowSpanFn call = [](const void* context, int y, int& x0, int& x1) {
    (*static_cast<const Span*>(context))(y, x0, x1);
  };
  return scanRegion(patch, image, y0, y1, xa, xb, call, &span, best);
}

}  // namespace didslam::frontend::detail
