// Active search: match a stored patch inside the innovation ellipse of its
// predicted pixel (SPEC §4, paper Eq. 9–10, Algorithm 5).
#pragma once

#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>
#include <didslam/zncc.hpp>

#include <cstdint>

namespace didslam {

/// What a search (or a candidate track) found. Bad input is not an outcome:
/// it is the Status the call returns.
enum class MatchOutcome : std::uint8_t {
  kMatched,       ///< best score >= tau_ncc; z is the measurement
  kNoMatch,       ///< no pixel of the region scored >= tau_ncc (or the region is empty)
  kAreaTooLarge,  ///< the region exceeds kMaxStride² max_search_area_px: not searched this frame
};

/// "matched", "no match", "area too large" (static strings).
const char* toString(MatchOutcome outcome);

/// The result of one search. z and the peak are in pixels, x right, y down,
/// the centre of the top-left pixel at (0, 0).
template <typename S>
struct PatchMatch {
  MatchOutcome outcome = MatchOutcome::kNoMatch;
  /// z_i: the refined measurement when outcome == kMatched (else the peak).
  Vec2<S> z = Vec2<S>::Zero();
  int peak_x_px = 0;  ///< best integer pixel (meaningful when evaluated > 0)
  int peak_y_px = 0;
  /// Best ZNCC in the region (kZnccNoScore when nothing was evaluated or
  /// every window was flat); reported whether or not it passed tau_ncc.
  float score = kZnccNoScore;
  /// Pixels of the region whose ZNCC was evaluated (the cost; the at most
  /// eight extra evaluations of the sub-pixel refinement are not counted).
  int evaluated = 0;
  /// Pixels in the region (ellipse ∩ box ∩ where a patch fits), counted
  /// before evaluation; equals evaluated unless the area limit was hit.
  int region_pixels = 0;
  /// Area of the gate ellipse, pi chi2 sqrt(det S_i), pixels².
  S ellipse_area_px = S(0);
};

/// Parameters of the active search. Checked by activeSearch().
template <typename S>
struct ActiveSearchParams {
  /// chi2(2, p_search): the gate of Eq. 9; > 0 (5.991 = 95 %).
  S chi2_gate = S(5.991);
  /// n_sigma: the bounding box of half-widths n_sigma sqrt(S_i(k, k)); > 0.
  S n_sigma = S(3);
  /// The largest region scanned pixel by pixel (> 0). A larger region is
  /// scanned coarse-to-fine: about this many windows on a lattice of stride
  /// s = ceil(sqrt(region / max_search_area_px)), scored at half resolution
  /// (2 x 2 block sums), then the kCoarseKept best lattice windows' cells
  /// (± s/2) at full resolution; a region needing a stride above kMaxStride
  /// is not searched (kAreaTooLarge). This bounds the cost per feature to
  /// max_search_area_px + kCoarseKept (kMaxStride + 1)² windows. kCoarseKept
  /// is 16, not 3: in a large ellipse over a dashed tape or a checkerboard
  /// the true peak is often only among the best dozen lattice scores
  /// (docs/results.md, "Faster motion").
  S max_search_area_px = S(1000);
  static constexpr int kMaxStride = 8;
  static constexpr int kCoarseKept = 16;
  /// The ZNCC windows the searches of one frame may evaluate together
  /// (>= 1): the per-frame bound on the search's cost. The engine shares it
  /// among the visible features, lowering each one's max_search_area_px to
  /// what is left per feature still to search; activeSearch(), one feature's
  /// search, does not read it.
  std::int64_t budget_windows = 20000;
  /// tau_ncc: the least ZNCC accepted as a match, in [-1, 1].
  float tau_ncc = 0.8f;
  /// Refine the integer peak to sub-pixel (a 2-D quadratic over its 3x3
  /// neighbourhood, clamped to ±0.5 px).
  bool subpixel = true;
};

/// Algorithm 5: every integer pixel z with
///   (z − h)^T S_i^-1 (z − h) <= chi2_gate              (Eq. 9)
/// and |z_k − h_k| <= n_sigma sqrt(S_i(k, k)), where a P x P window centred
/// on z fits in the image, is scored by ZNCC against `patch`; the best
/// (first in raster order on ties) with score >= tau_ncc becomes z_i.
/// S_i = H_i P H_i^T + R_uv (Eq. 10) is given in pixels²; only its lower
/// triangle is read.
///
/// Returns kOk when the search ran (the outcome says what it found),
/// kInvalidArgument for an invalid view, an invalid (never extracted) patch
/// or parameters out of range, kNonFinite for a NaN/Inf in h, S_i or the
/// parameters, kNotPositiveDefinite when S_i is not SPD. On an error the
/// result is reset to its defaults (kNoMatch, nothing evaluated).
/// A region over max_search_area_px pixels is searched coarse-to-fine (see
/// ActiveSearchParams), so its best pixel is the best of the windows
/// re-scanned at full resolution, not necessarily of the whole region.
/// No allocation; work is bounded as ActiveSearchParams says.
template <typename S>
Status activeSearch(const Patch& patch, const GreyImageView& image, const Vec2<S>& h,
                    const Mat2<S>& S_i, const ActiveSearchParams<S>& params,
                    PatchMatch<S>& result);

extern template Status activeSearch<float>(const Patch&, const GreyImageView&, const Vec2<float>&,
                                           const Mat2<float>&, const ActiveSearchParams<float>&,
                                           PatchMatch<float>&);
extern template Status activeSearch<double>(const Patch&, const GreyImageView&,
                                            const Vec2<double>&, const Mat2<double>&,
                                            const ActiveSearchParams<double>&,
                                            PatchMatch<double>&);

}  // namespace didslam
