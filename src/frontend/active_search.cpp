// Active search inside the innovation ellipse (SPEC §4, Eq. 9–10,
// Algorithm 5).
//
// Cost: the region is walked row by row over the exact span of the ellipse
// in that row, so no pixel of the bounding box outside the ellipse is
// visited, and each visited pixel costs one ZNCC (zncc_kernel.hpp: integer
// sums, the stored patch's mean and norm precomputed). A first pass counts
// the region (a few operations per row) so that an oversized region is
// scanned coarse-to-fine (or refused) before any ZNCC is spent on it.
#include <didslam/active_search.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "frontend/coarse_zncc.hpp"
#include "frontend/region_scan.hpp"
#include "frontend/scan_result.hpp"

namespace didslam {

const char* toString(MatchOutcome outcome) {
  switch (outcome) {
    case MatchOutcome::kMatched: return "matched";
    case MatchOutcome::kNoMatch: return "no match";
    case MatchOutcome::kAreaTooLarge: return "area too large";
  }
  return "unknown";
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// ceil/floor of a finite value, clamped to [lo, hi] before the conversion so
// that a prediction far off the image cannot overflow an int.
template <typename S>
int clampToInt(S v, int lo, int hi) {
  if (!(v >= S(lo))) return lo;
  if (v > S(hi)) return hi;
  return int(v);
}

// The search region of Eq. 9 with its bounding box. The gate is tested in
// adjugate form, (z − h)^T adj(S_i) (z − h) <= chi2 det(S_i), which is Eq. 9
// multiplied by det(S_i) > 0: S_i is never inverted (STYLE 11).
template <typename S>
struct SearchRegion {
  S hx, hy;
  S s11, s12, s22, det;
  S gate, gate_det;
  S box_u, box_v;  // half-widths n_sigma sqrt(S_i(k, k))
  int x_min, x_max, y_min, y_max;  // where a patch window fits

  bool inside(int x, int y) const {
    const S dx = S(x) - hx;
    const S dy = S(y) - hy;
    if (std::abs(dx) > box_u || std::abs(dy) > box_v) return false;
    return s22 * dx * dx - S(2) * s12 * dx * dy + s11 * dy * dy <= gate_det;  // Eq. 9
  }

  // Rows that can hold region pixels: the ellipse spans |dy| <= sqrt(chi2
  // S_22), cut by the box; one row of slack either side, the exact test
  // decides.
  void rows(int& y0, int& y1) const {
    const S ext = std::fmin(box_v, std::sqrt(gate * s22));
    y0 = clampToInt(std::ceil(hy - ext) - S(1), y_min, y_max + 1);
    y1 = clampToInt(std::floor(hy + ext) + S(1), y_min - 1, y_max);
  }

  // The region's pixels in row y are [x0, x1] (empty when x0 > x1): the
  // ellipse meets the row in the interval centred on hx + S_12 dy / S_22 of
  // half-width sqrt(det (chi2 S_22 − dy²)) / S_22; a row of an ellipse cut
  // by a box is one interval, so trimming its ends by the exact test is
  // enough.
  void span(int y, int& x0, int& x1) const {
    const S dy = S(y) - hy;
    S disc = det * (gate * s22 - dy * dy);
    if (disc < S(0)) disc = S(0);
    const S half = std::sqrt(disc) / s22;
    const S centre = hx + s12 * dy / s22;
    const S lo = std::fmax(centre - half, hx - box_u);
    const S hi = std::fmin(centre + half, hx + box_u);
    x0 = clampToInt(std::ceil(lo) - S(1), x_min, x_max + 1);
    x1 = clampToInt(std::floor(hi) + S(1), x_min - 1, x_max);
    while (x0 <= x1 && !inside(x0, y)) ++x0;
    while (x1 >= x0 && !inside(x1, y)) --x1;
  }
};

// The coarse-to-fine scan of a large region (see activeSearch). Lattice
// points are taken every s rows and every s pixels of each row's span,
// centred in both, and scored at half resolution (coarse_zncc.hpp: a full-
// resolution score sampled every s pixels misses a corner's narrow peak);
// the kCoarseKept best are re-scanned at full resolution over the lattice
// cell each stands for (± s/2), best-ranked first, so a tie between cells
// goes to the better-ranked one and, within a cell, to the first in raster
// order (deterministic either way; with an even s neighbouring cells share
// a pixel, which is then scanned twice).
template <typename S>
Status coarseToFine(const Patch& patch, const GreyImageView& image, const SearchRegion<S>& region,
                    int y0, int y1, int stride, const ActiveSearchParams<S>& params,
                    PatchMatch<S>& result) {
  constexpr int kKept = ActiveSearchParams<S>::kCoarseKept;
  frontend::detail::ScanBest kept[kKept];
  const frontend::detail::CoarsePatch coarse(patch);
  // A patch of 5 pixels or less has too few blocks (2 x 2 of them at most)
  // to rank anything, and a texture that lives in the last row and column
  // or repeats every 2 pixels is flat in its blocks: those are scored at
  // full resolution, as all were before.
  const bool half = frontend::detail::CoarsePatch::kQ >= 3 && coarse.textured();
  int evaluated = 0;
  // The lattice centred in the rows and in each row's span, so that every
  // region pixel is within s/2 of a lattice point: the cells refined below
  // cover the region.
  for (int y = y0 + ((y1 - y0) % stride) / 2; y <= y1; y += stride) {
    int x0, x1;
    region.span(y, x0, x1);
    if (x1 < x0) continue;
    for (int x = x0 + ((x1 - x0) % stride) / 2; x <= x1; x += stride) {
      const float score = half ? coarse.score(image, x, y)
                               : frontend::detail::znccCentred(patch, image, x, y);
      ++evaluated;
      // Insert into the kKept best (sorted, best first; strict '>' keeps
      // the earlier on ties).
      int k = kKept;
      while (k > 0 && score > kept[k - 1].score) --k;
      if (k == kKept) continue;
      for (int j = kKept - 1; j > k; --j) kept[j] = kept[j - 1];
      kept[k] = frontend::detail::ScanBest{score, x, y};
    }
  }
  frontend::detail::ScanBest best;
  for (int k = 0; k < kKept; ++k) {
    if (kept[k].score == kZnccNoScore) break;
    const int reach = stride / 2;
    const int ya = std::max(kept[k].y - reach, region.y_min);
    const int yb = std::min(kept[k].y + reach, region.y_max);
    const int xa = std::max(region.x_min, kept[k].x - reach);
    const int xb = std::min(region.x_max, kept[k].x + reach);
    const auto cellSpan = [&region, xa, xb](int y, int& x0, int& x1) {
      region.span(y, x0, x1);
      x0 = std::max(x0, xa);
      x1 = std::min(x1, xb);
    };
    evaluated += frontend::detail::scanRegion(patch, image, ya, yb, xa, xb, cellSpan, best);
  }
  return frontend::detail::concludeScan<S>(patch, image, best, evaluated, params.tau_ncc,
                                          params.subpixel, result);
}

template <typename S>
bool finite(const ActiveSearchParams<S>& p) {
  return std::isfinite(p.chi2_gate) && std::isfinite(p.n_sigma) &&
         std::isfinite(p.max_search_area_px) && std::isfinite(p.tau_ncc);
}

}  // namespace

template <typename S>
Status activeSearch(const Patch& patch, const GreyImageView& image, const Vec2<S>& h,
                    const Mat2<S>& S_i, const ActiveSearchParams<S>& params,
                    PatchMatch<S>& result) {
  result = PatchMatch<S>{};
  if (!image.valid() || !patch.valid()) return Status::kInvalidArgument;
  if (!finite(params)) return Status::kNonFinite;
  if (!(params.chi2_gate > S(0)) || !(params.n_sigma > S(0)) ||
      !(params.max_search_area_px > S(0)) || params.tau_ncc < -1.0f || params.tau_ncc > 1.0f)
    return Status::kInvalidArgument;
  if (!h.allFinite() || !std::isfinite(S_i(0, 0)) || !std::isfinite(S_i(1, 0)) ||
      !std::isfinite(S_i(1, 1)))
    return Status::kNonFinite;

  SearchRegion<S> region;
  region.hx = h.x();
  region.hy = h.y();
  region.s11 = S_i(0, 0);
  region.s12 = S_i(1, 0);
  region.s22 = S_i(1, 1);
  // 2x2 SPD test: positive leading minor and determinant.
  region.det = region.s11 * region.s22 - region.s12 * region.s12;
  if (!std::isfinite(region.det)) return Status::kNonFinite;
  if (!(region.s11 > S(0)) || !(region.det > S(0))) return Status::kNotPositiveDefinite;
  region.gate = params.chi2_gate;
  region.gate_det = params.chi2_gate * region.det;
  region.box_u = params.n_sigma * std::sqrt(region.s11);
  region.box_v = params.n_sigma * std::sqrt(region.s22);
  region.x_min = Patch::kHalf;
  region.x_max = image.width - 1 - Patch::kHalf;
  region.y_min = Patch::kHalf;
  region.y_max = image.height - 1 - Patch::kHalf;

  // Bounded cost: the analytic area first (O(1), refuses a huge ellipse
  // before walking its rows), then the exact pixel count (a thin ellipse
  // can hold more lattice pixels than its area).
  result.ellipse_area_px = S(kPi) * params.chi2_gate * std::sqrt(region.det);
  constexpr int kMaxStride = ActiveSearchParams<S>::kMaxStride;
  if (result.ellipse_area_px > S(kMaxStride * kMaxStride) * params.max_search_area_px) {
    result.outcome = MatchOutcome::kAreaTooLarge;
    return Status::kOk;
  }
  int y0 = 0;
  int y1 = -1;
  if (region.x_min <= region.x_max && region.y_min <= region.y_max) region.rows(y0, y1);
  // The spans of the first kCachedRows rows are kept from the count for the
  // scan (span() is a few square roots and exact tests per row; recomputing
  // it gives the same span, so the cache changes nothing but the cost).
  // Columns are kept in 16 bits (256 B of stack), so only for an image
  // narrower than 32768.
  constexpr int kCachedRows = 64;
  const int cachedRows = image.width <= 32767 ? kCachedRows : 0;
  std::int16_t cachedX0[kCachedRows];
  std::int16_t cachedX1[kCachedRows];
  int count = 0;
  int xa = region.x_max + 1;  // the columns the spans reach
  int xb = region.x_min - 1;
  for (int y = y0; y <= y1; ++y) {
    int x0, x1;
    region.span(y, x0, x1);
    if (y - y0 < cachedRows) {
      cachedX0[y - y0] = std::int16_t(x0);
      cachedX1[y - y0] = std::int16_t(x1);
    }
    if (x1 >= x0) {
      count += x1 - x0 + 1;
      xa = std::min(xa, x0);
      xb = std::max(xb, x1);
    }
  }
  result.region_pixels = count;
  if (S(count) > params.max_search_area_px) {
    // Coarse-to-fine (SPEC §4): a region too large to scan whole is scored on
    // a lattice of stride s (about max_search_area_px windows) at half
    // resolution, and the best kCoarseKept lattice windows are re-scanned at
    // full resolution over the cell they stand for. The half-resolution
    // score still peaks within s/2 of a corner for s <= kMaxStride; a larger
    // region is refused rather than sampled too thinly to find anything.
    const int stride = int(std::ceil(std::sqrt(S(count) / params.max_search_area_px)));
    if (stride > kMaxStride) {
      result.outcome = MatchOutcome::kAreaTooLarge;
      return Status::kOk;
    }
    return coarseToFine(patch, image, region, y0, y1, stride, params, result);
  }

  // Algorithm 5: keep the best ZNCC over the region (first in raster order
  // on ties, so the result is deterministic).
  frontend::detail::ScanBest best;
  const auto ellipseSpan = [&](int y, int& x0, int& x1) {
    if (y - y0 < cachedRows) {
      x0 = cachedX0[y - y0];
      x1 = cachedX1[y - y0];
    } else {
      region.span(y, x0, x1);
    }
  };
  const int evaluated =
      frontend::detail::scanRegion(patch, image, y0, y1, xa, xb, ellipseSpan, best);
  return frontend::detail::concludeScan<S>(patch, image, best, evaluated, params.tau_ncc,
                                          params.subpixel, result);
}

template Status activeSearch<float>(const Patch&, const GreyImageView&, const Vec2<float>&,
                                    const Mat2<float>&, const ActiveSearchParams<float>&,
                                    PatchMatch<float>&);
template Status activeSearch<double>(const Patch&, const GreyImageView&, const Vec2<double>&,
                                     const Mat2<double>&, const ActiveSearchParams<double>&,
                                     PatchMatch<double>&);

}  // namespace didslam
