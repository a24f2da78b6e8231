// Candidate tracking: follow a DI-D candidate's patch from frame to frame by
// ZNCC in a square window around its last pixel (SPEC §7).
#pragma once

#include <didslam/active_search.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Parameters of trackPatch(). Checked by it.
struct TrackParams {
  /// The largest halfWindow_px accepted: bounds the work per candidate to
  /// (2 kMaxHalfWindow_px + 1)² ZNCC evaluations.
  static constexpr int kMaxHalfWindow_px = 32;
  /// W: the window is ±W pixels around the rounded last pixel; 0..kMaxHalfWindow_px.
  int halfWindow_px = 8;
  /// The least ZNCC accepted, in [-1, 1].
  float tauNcc = 0.8f;
  /// Refine the peak to sub-pixel (as active search does).
  bool subpixel = true;
};

/// Scores every pixel of the (2W + 1)² window centred on round(last) where a
/// patch window fits and returns the best: kMatched with z refined to
/// sub-pixel when its ZNCC >= tauNcc, else kNoMatch (the candidate is lost).
/// result.evaluated counts the window's evaluated pixels; regionPixels
/// equals it; ellipseArea_px is 0 (there is no ellipse).
/// Returns kOk when the track ran, kInvalidArgument for an invalid view or
/// patch or parameters out of range, kNonFinite for NaN/Inf in `last`. On
/// an error the result is reset to its defaults.
template <typename S>
Status trackPatch(const Patch& patch, const GreyImageView& image, const Vec2<S>& last,
                  const TrackParams& params, PatchMatch<S>& result);

extern template Status trackPatch<float>(const Patch&, const GreyImageView&, const Vec2<float>&,
                                         const TrackParams&, PatchMatch<float>&);
extern template Status trackPatch<double>(const Patch&, const GreyImageView&, const Vec2<double>&,
                                          const TrackParams&, PatchMatch<double>&);

}  // namespace didslam
