// The checkerboard as a start marker (issue 13): a printed board of
// squares_x by squares_y squares of known side, found whole in a frame, its
// inner corners named by their place on the board, so that a camera that
// sees the board starts, and starts again, in the board's world frame.
//
// How: the board's black squares are the frame's dark quadrilaterals
// (QuadScan, with the dark threshold lowered so that squares touching at a
// corner come apart); two squares whose corners meet are diagonal
// neighbours, which places every square of a connected set on one lattice;
// a set as large as the board's black squares, spanning its squares, is the
// board, and the colour of its corner squares tells which way round it
// lies. Each inner corner is the mean of the two squares' corners that meet
// there (each a meet of two fitted edges).
//
// The board's world frame (the one of the checkerboard sequence): seen from
// the front with its squares_x side along the top and a black square at the
// top-left, the origin is the inner corner by that square, x to the right
// along the squares_x side, y down, z into the board.
// One side even and one odd, so that the corner squares' colours differ and
// a half turn cannot be mistaken (a board whose sides are both even or both
// odd is refused by init()).
#pragma once

#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/image.hpp>
#include <didslam/pose.hpp>
#include <didslam/quad_scan.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Parameters of the board detector, checked by CheckerboardDetector::init().
struct CheckerboardParams {
  /// Squares along the board's x and y, in [3, kMaxSquaresPerSide], one
  /// even and one odd. The checkerboard sequence's board: 10 x 7.
  int squares_x = 10;
  int squares_y = 7;
  /// Of each square: the shortest side accepted, pixels (QuadScanParams).
  int min_side_px = 20;
  int min_contrast = 40;
  float max_edge_rms_px = 0.35f;
  int max_trace_steps = 400000;
  /// Below 50: pixels near a corner where two black squares touch are not
  /// dark, and the squares are traced apart where blur joins their
  /// corners. On the checkerboard sequence the whole board is found in 686
  /// of its 736 frames at 20 (691, 642, 41 and 0 at 20, 30, 40 and 50
  /// before long edge profiles were sampled every 0.5 px).
  int dark_percent = 20;
};

/// The board found: its inner corners (squares_x - 1) x (squares_y - 1),
/// distorted pixels, row by row from the origin: corner (i, j) at
/// corner_uv[j * (squares_x - 1) + i], at (i, j) squares from the origin.
template <typename S>
struct CheckerboardDetection {
  static constexpr int kMaxInnerCorners = 15 * 15;
  Vec2<S> corner_uv[kMaxInnerCorners];
  int inner_x = 0, inner_y = 0;  ///< inner corners along x and y
  /// The largest distance between the two squares' estimates of one inner
  /// corner, pixels: how well the squares agree.
  float worst_disagreement_px = 0.0f;
  const Vec2<S>& at(int i, int j) const { return corner_uv[j * inner_x + i]; }
};

/// Constructing cannot fail; init() can.
template <typename S>
class CheckerboardDetector {
 public:
  static constexpr int kMaxSquaresPerSide = 16;
  static_assert((kMaxSquaresPerSide - 1) * (kMaxSquaresPerSide - 1) <= CheckerboardDetection<S>::kMaxInnerCorners,
                "the largest board's inner corners fit a detection");
  static constexpr int kMaxQuads = 256;  ///< dark quadrilaterals kept from a frame (a 16 x 16 board has 128 black squares)

  /// kInvalidArgument for an invalid camera, a board out of range or with
  /// both sides even or both odd, or scan parameters out of range.
  Status init(const CameraModel<S>& camera, const CheckerboardParams& params);

  /// Finds the whole board in `image`. kOk with its inner corners; kNotFound
  /// when no set of squares is the board (part of it hidden or out of view,
  /// or two squares disagree on an inner corner by more than a quarter of
  /// the smallest square's side); kBudgetExhausted when the scan's budget
  /// ran out and the quads found by then were not the board; kBadState
  /// before init(); kBadData for an image not of the camera's size.
  Status detect(const GreyImageView& image, CheckerboardDetection<S>* out);

  const QuadScanStats& stats() const { return scan_.stats(); }
  /// Squares in the largest connected set of the last detect().
  int largestSet() const { return largest_set_; }
  /// Quads of the last detect() beyond kMaxQuads, not considered.
  int droppedQuads() const { return dropped_quads_; }

 private:
  struct Placed {
    int cx = 0, cy = 0;  ///< lattice cell
    int rotation = -1;   ///< which of the quad's corners is the cell's top-left; -1: not placed
  };
  int linkCorners();
  int placeFrom(int seed, int mark);
  bool boardFrom(int mark, int count, CheckerboardDetection<S>* out);

  QuadScan<S> scan_;
  CheckerboardParams params_{};
  Quad<S> quads_[kMaxQuads];
  int n_quads_ = 0;
  /// For quad q's corner k: the (quad, corner) it meets, or -1.
  std::int16_t link_quad_[kMaxQuads][4] = {};
  std::int8_t link_corner_[kMaxQuads][4] = {};
  Placed placed_[kMaxQuads];
  std::int16_t set_of_[kMaxQuads] = {};
  std::int16_t queue_[kMaxQuads] = {};
  // Each inner corner's sum of estimates and their count (boardFrom).
  Vec2<S> corner_sum_[CheckerboardDetection<S>::kMaxInnerCorners];
  std::uint8_t corner_seen_[CheckerboardDetection<S>::kMaxInnerCorners] = {};
  int largest_set_ = 0;
  int dropped_quads_ = 0;
};

/// The four outermost inner corners as reference points (SPEC §9): (0, 0),
/// (inner_x - 1, 0), (inner_x - 1, inner_y - 1), (0, inner_y - 1) squares
/// of side square_m from the origin, z = 0. kInvalidArgument for a side not
/// > 0 or a detection without corners.
template <typename S>
Status checkerboardReferencePoints(const CheckerboardDetection<S>& board, S square_m, ReferencePoint<S> out[4]);

extern template class CheckerboardDetector<float>;
extern template class CheckerboardDetector<double>;

}  // namespace didslam
