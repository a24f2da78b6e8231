// The start marker (SPEC §9, issue 13): finds a printed square marker in a
// frame and gives its four outer corners, so that a live camera can start,
// and start again after a loss, without anybody clicking reference points.
//
// The marker: a black square on a white margin, its black border a fifth of
// its side wide, and inside it a 3x3 code of black and white cells (the
// synthetic camera's marker; `docs/marker.svg` prints it). The code has no
// rotational or mirror symmetry, so it tells which corner is which: the
// world frame is the marker's, the same at every start.
//
// Why a coded square and not a checkerboard: its four corners are found from
// four straight edges, each fitted to many sub-pixel edge points, so one
// detection gives corners good to a fraction of a pixel with a few passes
// over the image and 12 KiB of state; and its code rejects the black squares
// of a scene that are not the marker (a checkerboard's, a window's), which a
// bare square cannot. A checkerboard needs its grid assembled from many
// squares to tell its corners apart.
//
// Bounded work: QuadScan's (quad_scan.hpp), then the code read on each
// quad. The detector never allocates; its storage is its own (12.6 KiB).
// Measured: `didslam_bench_marker` under callgrind.
#pragma once

#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/image.hpp>
#include <didslam/pose.hpp>
#include <didslam/quad_scan.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The marker's 3x3 code, row-major from its top-left cell, 1 = black.
inline constexpr std::uint8_t kSquareMarkerCode[9] = {1, 0, 1,
                                                      1, 1, 0,
                                                      0, 1, 0};
/// The black border's width and the white margin's, as fractions of the
/// black square's side; the code fills the rest (3 cells of 0.2).
inline constexpr double kSquareMarkerBorder = 0.2;
inline constexpr double kSquareMarkerMargin = 0.14;

/// Parameters of the detector, checked by SquareMarkerDetector::init().
struct SquareMarkerParams {
  /// The shortest side of the marker's black square accepted, pixels, in
  /// [20, the build's largest image width]. The edge search needs 34 px or
  /// more; below that nothing is found.
  int min_side_px = 40;
  /// The least difference between the marker's white and its black, grey
  /// levels, in [10, 255].
  int min_contrast = 40;
  /// The RMS distance of the sub-pixel edge points from their fitted lines
  /// above which a detection is refused, pixels, > 0. Blur, noise and a
  /// straight-on view give 0.05–0.2 px; an edge bent by an occluder more.
  float max_edge_rms_px = 0.35f;
  /// Contour-tracing steps per detect() call (all contours), >= 1000.
  int max_trace_steps = 400000;
};

/// One detected marker: its black square's outer corners, distorted pixels,
/// in marker order (top-left, top-right, bottom-right, bottom-left, read
/// with the code upright).
template <typename S>
struct SquareMarkerDetection {
  Vec2<S> corner_uv[4];
  float side_px = 0.0f;      ///< the shortest side, pixels
  float contrast = 0.0f;     ///< white minus black, grey levels
  float edge_rms_px = 0.0f;  ///< RMS of the edge points about their lines
};

/// The marker detector: of the frame's dark quadrilaterals (QuadScan), the
/// largest whose code reads as kSquareMarkerCode. Constructing cannot fail;
/// init() can.
template <typename S>
class SquareMarkerDetector {
 public:
  /// kInvalidArgument for an invalid camera or parameters out of range.
  Status init(const CameraModel<S>& camera, const SquareMarkerParams& params);

  /// Finds the marker in `image` (the camera's size). kOk with the largest
  /// marker whose edges are straight and whose code reads right (of those
  /// found before the tracing budget ran out); kNotFound when there is
  /// none; kBudgetExhausted when the budget ran out before any was found
  /// (a half-searched frame is no evidence that there is none);
  /// kBadState before init(); kBadData for an image not of the camera's
  /// size or larger than the build's maximum.
  Status detect(const GreyImageView& image, SquareMarkerDetection<S>* out);

  /// What the last detect() traced and fitted.
  const QuadScanStats& stats() const { return scan_.stats(); }
  /// Quads of the last detect() whose code read as the marker's.
  int decoded() const { return decoded_; }

 private:
  bool decode(const GreyImageView& image, SquareMarkerDetection<S>* d) const;

  QuadScan<S> scan_;
  CameraModel<S> camera_;
  SquareMarkerParams params_{};
  int decoded_ = 0;
};

/// The marker's corners as reference points (SPEC §9) for Engine::init: the
/// marker's black square of side `side_m`, centred at `centre_W`, its x and
/// y along W's x and y (x to the right and y down as the code reads), in
/// the plane z = centre_W.z. kInvalidArgument for a side not > 0 or a
/// non-finite centre.
template <typename S>
Status squareMarkerReferencePoints(const SquareMarkerDetection<S>& marker, S side_m,
                                   const Vec3<S>& centre_W, ReferencePoint<S> out[4]);

extern template class SquareMarkerDetector<float>;
extern template class SquareMarkerDetector<double>;

}  // namespace didslam
