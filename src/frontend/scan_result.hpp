// The common end of every ZNCC scan (active search, candidate tracking):
// record the best window, apply tau_ncc, refine the peak to sub-pixel.
#pragma once

#include <didslam/active_search.hpp>

#include "frontend/peak_refinement.hpp"
#include "frontend/zncc_kernel.hpp"

namespace didslam::frontend::detail {

template <typename S>
Status concludeScan(const Patch& patch, const GreyImageView& image, const ScanBest& best,
                    int evaluated, float tau_ncc, bool subpixel, PatchMatch<S>& result) {
  const int bestX = best.x;
  const int bestY = best.y;
  result.evaluated = evaluated;
  result.score = best.score;
  result.peak_x_px = bestX;
  result.peak_y_px = bestY;
  result.z = Vec2<S>(S(bestX), S(bestY));
  if (evaluated == 0 || best.score < tau_ncc) {
    result.outcome = MatchOutcome::kNoMatch;
    return Status::kOk;
  }
  if (subpixel) {
    float dx = 0.0f;
    float dy = 0.0f;
    refinePeakAt(patch, image, bestX, bestY, best.score, dx, dy);
    result.z = Vec2<S>(S(bestX) + S(dx), S(bestY) + S(dy));
  }
  result.outcome = MatchOutcome::kMatched;
  return Status::kOk;
}

}  // namespace didslam::frontend::detail
