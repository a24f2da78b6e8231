// QuadScan: the dark quadrilaterals of a frame, with sub-pixel corners — the
// mechanism under the start markers (square_marker.hpp: a coded square;
// checkerboard_marker.hpp: a board of squares), which decide which of them
// are theirs.
//
// Per frame: each 16 px tile's threshold from the darkest and brightest
// pixel of its 3x3 tiles; a pass testing each pixel as the top of a dark
// region; the outer contour of each region traced once (4-connected,
// from its first pixel in raster order), a region too thin to be a square
// or a contour that meanders (longer than three times its bounding box)
// dropped; contours with four straight sides kept; each side fitted (total
// least squares) to 24 sub-pixel edge points in undistorted coordinates,
// each located by the area under the grey-level profile across the edge;
// the corners the lines' intersections, distorted back to pixels.
//
// Bounded work: at most `max_trace_steps` tracing steps a frame, each
// contour at most kMaxContourPoints long; no heap; 12.5 KiB of state.
#pragma once

#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/image.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Parameters of the scan, checked by QuadScan::init().
struct QuadScanParams {
  /// The shortest side accepted, pixels, in [20, the build's largest image
  /// width]. The edge search needs about 26 px; below that nothing is found.
  int min_side_px = 40;
  /// The least difference between a quad's dark and the light around it,
  /// grey levels, in [10, 255].
  int min_contrast = 40;
  /// The RMS distance of the sub-pixel edge points from their fitted lines
  /// above which a quad is refused, pixels, > 0. Blur, noise and a
  /// straight-on view give 0.002–0.2 px; an edge bent by an occluder more.
  float max_edge_rms_px = 0.35f;
  /// Contour-tracing steps per frame (all contours), >= 1000.
  int max_trace_steps = 400000;
  /// How far each side's edge is searched for across it, inward and
  /// outward, as a fraction of the side, in [0.05, 0.45] (at most 10 px):
  /// what dark lies inside a quad and light outside it. 0.12 for the coded
  /// marker (its code begins 0.2 in, its margin ends 0.14 out); a
  /// checkerboard's squares are dark and light a whole side deep.
  float edge_reach = 0.12f;
  /// Where between a tile's darkest and brightest a pixel stops being dark,
  /// percent, in [10, 90]. 50 for a lone square; lower to part the squares
  /// of a checkerboard where their corners touch.
  int dark_percent = 50;
};

/// A dark quadrilateral: its corners in distorted pixels, clockwise on
/// screen (x right, y down), from a corner the scan chose.
template <typename S>
struct Quad {
  Vec2<S> corner_uv[4];
  float side_px = 0.0f;      ///< the shortest side, pixels
  float contrast = 0.0f;     ///< across its edges, grey levels (mean rise of the profiles)
  float edge_rms_px = 0.0f;  ///< RMS of the edge points about their lines
};

/// What the last scan did.
struct QuadScanStats {
  int contours_traced = 0;  ///< traces that closed
  int quads = 0;            ///< closed contours with four straight sides
  int refined = 0;          ///< of those, with four fitted edges: returned by next()
  int trace_steps = 0;      ///< steps spent tracing
};

/// Constructing cannot fail; init() can.
template <typename S>
class QuadScan {
 public:
  static constexpr int kTile_px = 16;
  static constexpr int kMaxTilesX = (BasicConfig<S>::kMaxImageWidth + kTile_px - 1) / kTile_px;
  static constexpr int kMaxTilesY = (BasicConfig<S>::kMaxImageHeight + kTile_px - 1) / kTile_px;
  static constexpr int kMaxContourPoints = 2048;
  /// Edge points fitted on each side.
  static constexpr int kEdgeSamples = 24;

  /// kInvalidArgument for an invalid camera or parameters out of range.
  Status init(const CameraModel<S>& camera, const QuadScanParams& params);

  /// Begins a scan of `image` (which must stay valid until the scan ends).
  /// kBadState before init(); kBadData for an image not of the camera's
  /// size or larger than the build's maximum.
  Status start(const GreyImageView& image);

  /// The next quad in raster order of its top: kOk; kNotFound when the
  /// frame has no more; kBudgetExhausted when the tracing budget ran out
  /// (the scan ends there); kBadState without a scan begun.
  Status next(Quad<S>* quad);

  const QuadScanStats& stats() const { return stats_; }
  const QuadScanParams& params() const { return params_; }

 private:
  struct Point16 {
    std::int16_t x, y;
  };
  void computeThresholds(const GreyImageView& image);
  bool dark(const GreyImageView& image, int x, int y) const;
  bool deepBelow(const GreyImageView& image, int x, int y) const;
  int trace(const GreyImageView& image, int x0, int y0, int* budget);
  bool fitQuad(int n, int corner_index[4]) const;
  bool refine(const GreyImageView& image, const int corner_index[4], Quad<S>* d) const;

  CameraModel<S> camera_;
  QuadScanParams params_{};
  bool initialised_ = false;
  GreyImageView image_{};  ///< of the scan under way (invalid: none)
  int budget_ = 0, next_x_ = 0, next_y_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::uint8_t threshold_[kMaxTilesX * kMaxTilesY] = {};
  std::uint8_t tile_min_[kMaxTilesX * kMaxTilesY] = {};
  std::uint8_t tile_max_[kMaxTilesX * kMaxTilesY] = {};
  Point16 contour_[kMaxContourPoints] = {};
  QuadScanStats stats_{};
};

extern template class QuadScan<float>;
extern template class QuadScan<double>;

}  // namespace didslam
