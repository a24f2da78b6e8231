// Candidate tracking: follow a DI-D candidate's patch from frame to frame by
// ZNCC in a square window around where the camera's motion puts it (SPEC §7).
#pragma once

#include <didslam/active_search.hpp>
#include <didslam/camera_model.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Parameters of trackPatch(). Checked by it.
struct TrackParams {
  /// The largest half_window_px accepted: bounds the work per candidate to
  /// (2 kMaxHalfWindow_px + 1)² ZNCC evaluations.
  static constexpr int kMaxHalfWindow_px = 32;
  /// W: the window is ±W pixels around the rounded last pixel; 0..kMaxHalfWindow_px.
  int half_window_px = 8;
  /// The least ZNCC accepted, in [-1, 1].
  float tau_ncc = 0.8f;
  /// Refine the peak to sub-pixel (as active search does).
  bool subpixel = true;
  /// The nearest depth a candidate may have, metres (> 0): the min_depth_m
  /// of predictCandidateWindow() when the engine places the window;
  /// trackPatch() does not read it.
  float min_depth_m = 0.25f;
};

/// The window in which a candidate is searched this frame (SPEC §7).
template <typename S>
struct CandidateWindow {
  Vec2<S> centre = Vec2<S>::Zero();  ///< pixels
  int half_window_px = 0;             ///< the square's half-width, <= kMaxHalfWindow_px
  S band_px = S(0);                  ///< length of the depth band in the image, pixels
};

/// Where a candidate seen at pixel uv_prev from pose_prev appears from
/// pose_now (SPEC §7): the ray through uv_prev, over the depths
/// [min_depth_m, infinity) the unknown point may have, projected from
/// pose_now. Its image is a segment (the epipolar band) whose length is the
/// parallax that the depth can still produce between the two poses; the
/// window is that segment's bounding square widened by margin_px on every
/// side (the pose uncertainty and the match noise), its half-width capped
/// at TrackParams::kMaxHalfWindow_px. kBehindCamera when even the point at
/// infinity is behind pose_now (the candidate cannot be seen),
/// kInvalidArgument for a min_depth_m or margin_px not positive and finite,
/// the camera's kNotConverged / kNonFinite otherwise.
template <typename S>
Status predictCandidateWindow(const CameraModel<S>& camera, const Pose<S>& pose_prev,
                              const Vec2<S>& uv_prev, const Pose<S>& pose_now, S min_depth_m,
                              S margin_px, CandidateWindow<S>& out);

extern template Status predictCandidateWindow<float>(const CameraModel<float>&,
                                                     const Pose<float>&, const Vec2<float>&,
                                                     const Pose<float>&, float, float,
                                                     CandidateWindow<float>&);
extern template Status predictCandidateWindow<double>(const CameraModel<double>&,
                                                      const Pose<double>&, const Vec2<double>&,
                                                      const Pose<double>&, double, double,
                                                      CandidateWindow<double>&);

/// Scores every pixel of the (2W + 1)² window centred on round(last) (the
/// candidate's last pixel, or the centre predictCandidateWindow gives) where a
/// patch window fits and returns the best: kMatched with z refined to
/// sub-pixel when its ZNCC >= tau_ncc, else kNoMatch (the candidate is lost).
/// result.evaluated counts the window's evaluated pixels; region_pixels
/// equals it; ellipse_area_px is 0 (there is no ellipse).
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
