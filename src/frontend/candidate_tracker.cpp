// Candidate tracking by ZNCC in a square window (SPEC §7). Unlike active
// search there is no innovation ellipse: a candidate is not in the filter
// state yet, so its motion is bounded only by the window.
#include <didslam/candidate_tracker.hpp>

#include <cmath>

#include "frontend/scan_result.hpp"

namespace didslam {

namespace {

template <typename S>
int clampToInt(S v, int lo, int hi) {
  if (!(v >= S(lo))) return lo;
  if (v > S(hi)) return hi;
  return int(v);
}

}  // namespace

template <typename S>
Status trackPatch(const Patch& patch, const GreyImageView& image, const Vec2<S>& last,
                  const TrackParams& params, PatchMatch<S>& result) {
  result = PatchMatch<S>{};
  if (!image.valid() || !patch.valid()) return Status::kInvalidArgument;
  if (!std::isfinite(params.tauNcc)) return Status::kNonFinite;
  if (params.halfWindow_px < 0 || params.halfWindow_px > TrackParams::kMaxHalfWindow_px ||
      params.tauNcc < -1.0f || params.tauNcc > 1.0f)
    return Status::kInvalidArgument;
  if (!last.allFinite()) return Status::kNonFinite;

  // The window, cut to where a patch fits. Rounding is done after clamping
  // into a range an int holds, so a far-off pixel gives an empty window.
  const int w = params.halfWindow_px;
  const int xMin = Patch::kHalf;
  const int xMax = image.width - 1 - Patch::kHalf;
  const int yMin = Patch::kHalf;
  const int yMax = image.height - 1 - Patch::kHalf;
  const S bigX = S(image.width + 2 * w + 2);
  const S bigY = S(image.height + 2 * w + 2);
  const int cx = int(std::floor(std::fmax(-bigX, std::fmin(bigX, last.x())) + S(0.5)));
  const int cy = int(std::floor(std::fmax(-bigY, std::fmin(bigY, last.y())) + S(0.5)));
  const int x0 = clampToInt(S(cx - w), xMin, xMax + 1);
  const int x1 = clampToInt(S(cx + w), xMin - 1, xMax);
  const int y0 = clampToInt(S(cy - w), yMin, yMax + 1);
  const int y1 = clampToInt(S(cy + w), yMin - 1, yMax);

  frontend::detail::ScanBest best;
  int evaluated = 0;
  if (x0 <= x1) {
    for (int y = y0; y <= y1; ++y) {
      frontend::detail::scanRow(patch, image, y, x0, x1, best);
      evaluated += x1 - x0 + 1;
    }
  }
  result.regionPixels = evaluated;
  return frontend::detail::concludeScan<S>(patch, image, best, evaluated, params.tauNcc,
                                          params.subpixel, result);
}

template Status trackPatch<float>(const Patch&, const GreyImageView&, const Vec2<float>&,
                                  const TrackParams&, PatchMatch<float>&);
template Status trackPatch<double>(const Patch&, const GreyImageView&, const Vec2<double>&,
                                   const TrackParams&, PatchMatch<double>&);

}  // namespace didslam
