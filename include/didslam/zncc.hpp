// Zero-mean normalised cross-correlation between a stored patch and an image
// (SPEC §4: the active-search and candidate-tracking score).
#pragma once

#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// The score of a pair that cannot be correlated: either side is flat (zero
/// variance). It is below every real score (those lie in [-1, 1]), so it
/// fails any threshold tau_ncc and never wins a search; never NaN.
inline constexpr float kZnccNoScore = -2.0f;

/// ZNCC between `patch` and the P x P image window centred on (x_px, y_px):
///   (n Σab − Σa Σb) / sqrt((n Σa² − (Σa)²)(n Σb² − (Σb)²)),  n = P²,
/// in [-1, 1]: 1 for identical texture, invariant to gain > 0 and offset of
/// either side; kZnccNoScore when either side is flat. kInvalidArgument for
/// an invalid view or patch, kOutsideImage when the window does not fit (see
/// patchFits()). On failure score is kZnccNoScore.
Status zncc(const Patch& patch, const GreyImageView& image, int x_px, int y_px, float& score);

/// ZNCC between two stored patches (same conventions; kInvalidArgument when
/// either is invalid).
Status zncc(const Patch& a, const Patch& b, float& score);

}  // namespace didslam
