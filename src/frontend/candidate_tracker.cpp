// Candidate tracking by ZNCC in a square window (SPEC §7). Unlike active
// search there is no innovation ellipse: a candidate is not in the filter
// state yet, so the window comes from the camera's motion and the depths
// the candidate may have.
#include <didslam/candidate_tracker.hpp>
#include <didslam/delayed_init.hpp>
#include <didslam/rotation.hpp>

#include <cmath>

#include "frontend/region_scan.hpp"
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
Status predictCandidateWindow(const CameraModel<S>& camera, const Pose<S>& pose_prev,
                              const Vec2<S>& uv_prev, const Pose<S>& pose_now, S min_depth_m,
                              S margin_px, CandidateWindow<S>& out) {
  if (!std::isfinite(min_depth_m) || !(min_depth_m > S(0)) || !std::isfinite(margin_px) ||
      !(margin_px > S(0)))
    return Status::kInvalidArgument;
  Vec3<S> d;
  Status st = worldRay<S>(camera, pose_prev, uv_prev, d);
  if (st != Status::kOk) return st;
  // In the rho-scaled form of Eq. 8, h_C = R_CW (rho (r_prev - r_now) + d):
  // rho = 0 is the point at infinity (pure rotation), rho = 1/min_depth the
  // nearest; the image of the band lies between their projections.
  const Mat3<S> R_CW = rotationMatrix(pose_now.q_WC).transpose();
  const Vec3<S> far_C = R_CW.lazyProduct(d);
  if (!(far_C.z() > S(0))) return Status::kBehindCamera;
  Vec2<S> far_uv;
  st = camera.project(far_C, far_uv, nullptr);
  if (st != Status::kOk) return st;
  Vec2<S> lo = far_uv, hi = far_uv;
  const Vec3<S> near_C =
      R_CW.lazyProduct(Vec3<S>((pose_prev.r_WC - pose_now.r_WC) / min_depth_m + d));
  Vec2<S> near_uv;
  // A near end behind the camera (or projected off to nowhere) leaves the
  // far end alone: the depths seen from pose_now start in front of it.
  if (near_C.z() > S(0) && camera.project(near_C, near_uv, nullptr) == Status::kOk &&
      near_uv.allFinite()) {
    lo = lo.cwiseMin(near_uv);
    hi = hi.cwiseMax(near_uv);
  }
  out = CandidateWindow<S>{};
  out.centre = (lo + hi) * S(0.5);
  out.band_px = (hi - lo).norm();
  const S half = std::fmax(hi.x() - lo.x(), hi.y() - lo.y()) * S(0.5) + margin_px;
  out.half_window_px = clampToInt(std::ceil(half), 1, TrackParams::kMaxHalfWindow_px);
  return Status::kOk;
}

template <typename S>
Status trackPatch(const Patch& patch, const GreyImageView& image, const Vec2<S>& last,
                  const TrackParams& params, PatchMatch<S>& result) {
  result = PatchMatch<S>{};
  if (!image.valid() || !patch.valid()) return Status::kInvalidArgument;
  if (!std::isfinite(params.tau_ncc)) return Status::kNonFinite;
  if (params.half_window_px < 0 || params.half_window_px > TrackParams::kMaxHalfWindow_px ||
      params.tau_ncc < -1.0f || params.tau_ncc > 1.0f)
    return Status::kInvalidArgument;
  if (!last.allFinite()) return Status::kNonFinite;

  // The window, cut to where a patch fits. Rounding is done after clamping
  // into a range an int holds, so a far-off pixel gives an empty window.
  const int w = params.half_window_px;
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
  const auto wholeRow = [x0, x1](int, int& row_x0, int& row_x1) {
    row_x0 = x0;
    row_x1 = x1;
  };
  const int evaluated = frontend::detail::scanRegion(patch, image, y0, y1, x0, x1, wholeRow, best);
  result.region_pixels = evaluated;
  return frontend::detail::concludeScan<S>(patch, image, best, evaluated, params.tau_ncc,
                                          params.subpixel, result);
}

template Status predictCandidateWindow<float>(const CameraModel<float>&, const Pose<float>&,
                                              const Vec2<float>&, const Pose<float>&, float,
                                              float, CandidateWindow<float>&);
template Status predictCandidateWindow<double>(const CameraModel<double>&, const Pose<double>&,
                                               const Vec2<double>&, const Pose<double>&, double,
                                               double, CandidateWindow<double>&);
template Status trackPatch<float>(const Patch&, const GreyImageView&, const Vec2<float>&,
                                  const TrackParams&, PatchMatch<float>&);
template Status trackPatch<double>(const Patch&, const GreyImageView&, const Vec2<double>&,
                                   const TrackParams&, PatchMatch<double>&);

}  // namespace didslam
