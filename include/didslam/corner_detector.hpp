// Corner detection over a grid of cells, filling only the cells the caller
// marks empty (SPEC §7 "Detection").
//
// Detector: Shi–Tomasi (minimum eigenvalue of the structure tensor), not
// FAST-9. Reasons: (1) its score is exactly the quantity that makes a
// correlation peak well localised in both directions (Shi & Tomasi, "Good
// features to track", 1994), so "strongest first" ranks corners by how well
// ZNCC active search will track them, which is what the patches are for;
// (2) the score is a continuous, deterministic number to rank and threshold
// (FAST's is a heuristic on a 16-pixel ring); (3) its work per pixel is
// fixed, with no data-dependent early exits, so the worst case equals the
// typical case. It costs more per pixel than FAST, which the grid keeps
// small: only empty cells are scanned, at most max_cells_per_call of them.
#pragma once

#include <didslam/config.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>

#include <cstddef>
#include <cstdint>

namespace didslam {

/// A detected corner: integer pixel and Shi–Tomasi score.
struct Corner {
  int x_px = 0;
  int y_px = 0;
  /// Smaller eigenvalue of the mean structure tensor over the 3x3 window,
  /// (grey levels / pixel)².
  float score = 0.0f;
};

/// An integer pixel the detector must keep away from (an existing feature or
/// candidate, so that a new corner never duplicates one across a cell edge).
struct PixelCoord {
  int x_px = 0;
  int y_px = 0;
};

/// Parameters of the detector. Checked by CornerDetector::init().
struct CornerDetectorParams {
  /// Side of a grid cell, pixels, in [CornerDetector::kMinCellSize_px,
  /// kMaxCellSize_px]. Cell (cx, cy) covers x in [cx c, (cx + 1) c), y
  /// likewise; the last row and column of cells may be partial.
  int cell_size_px = 32;
  /// The least score of a corner, (grey levels / pixel)², >= 0. 25 keeps
  /// corners whose weaker gradient direction has an RMS of 5 grey levels
  /// per pixel.
  float min_score = 25.0f;
  /// At most this many empty cells are scanned per call (>= 1), which bounds
  /// the work; cells are visited in raster order from the one given to
  /// detect(), so a caller can rotate the start from frame to frame.
  int max_cells_per_call = 64;
};

/// What one detect() call did.
struct DetectionStats {
  int cells_scanned = 0;    ///< empty cells whose pixels were scored
  int pixels_scored = 0;    ///< Shi–Tomasi responses computed (including the NMS halo)
  int corners_found = 0;    ///< cells that held a corner above min_score
  int corners_rejected = 0; ///< of those, dropped for spacing or capacity
};

/// Shi–Tomasi corners, at most one per empty cell (its strongest local
/// maximum of the score over 3x3 neighbours, non-maximum suppression), then
/// all cells' corners strongest first (ties: lower cell index first),
/// greedily keeping a corner only when it lies at least a patch (P pixels,
/// Chebyshev distance) from every corner kept before it and from every
/// `avoid` pixel; at most `capacity` are returned. Every corner lies at
/// least kBorder_px (half a patch + 1) inside the image, so its patch and
/// the 3x3 neighbourhood of a sub-pixel refinement both fit.
///
/// The object holds the parameters only; detect() works in the caller's
/// workspace (one entry per possible cell), which an engine can share with
/// a stage that is idle while it detects. It never allocates. Constructing
/// cannot fail; init() can.
class CornerDetector {
 public:
  /// A cell's best corner before ranking, in 8 bytes: the pixel fits 16
  /// bits and determines the cell.
  struct CellCorner {
    float score;
    std::uint16_t x_px;
    std::uint16_t y_px;
  };
  static_assert(ConfigF::kMaxImageWidth <= 65535 && ConfigF::kMaxImageHeight <= 65535,
                "CellCorner keeps a pixel in 16 bits");
  /// The 3x3 structure-tensor window. (5x5 was tried: its score peaks 1.5 px
  /// inside a sharp corner; 3x3 keeps the detected pixel within 1 px.)
  static constexpr int kWindowRadius_px = 1;
  static constexpr int kBorder_px =
      Patch::kHalf + 1 > kWindowRadius_px + 2 ? Patch::kHalf + 1 : kWindowRadius_px + 2;
  static constexpr int kMinCellSize_px = Patch::kSize > 16 ? Patch::kSize : 16;
  static constexpr int kMaxCellSize_px = 64;
  static constexpr int kMaxGridCols =
      (ConfigF::kMaxImageWidth + kMinCellSize_px - 1) / kMinCellSize_px;
  static constexpr int kMaxGridRows =
      (ConfigF::kMaxImageHeight + kMinCellSize_px - 1) / kMinCellSize_px;
  /// The size of an occupancy array that fits every image and cell size.
  static constexpr int kMaxCells = kMaxGridCols * kMaxGridRows;
  /// detect()'s workspace: kMaxCells CellCorners.
  static constexpr std::size_t kWorkspaceBytes = sizeof(CellCorner) * std::size_t(kMaxCells);

  CornerDetector() = default;

  /// kInvalidArgument for parameters out of range (the detector then keeps
  /// its previous parameters; before a successful init() detect() fails).
  Status init(const CornerDetectorParams& params);

  bool initialised() const { return initialised_; }
  const CornerDetectorParams& params() const { return params_; }

  /// Grid size for an image of the given size with the current cell size.
  int gridCols(int width_px) const;
  int gridRows(int height_px) const;

  /// Detects into out[0 .. count). `occupied` has gridCols(width) x
  /// gridRows(height) bytes, row-major (cell (cx, cy) at cy * cols + cx),
  /// nonzero for a cell that holds a feature or candidate; `occupied_count`
  /// must equal that size. `avoid` (may be null when avoid_count is 0) are
  /// pixels new corners keep a patch away from. Scanning starts at cell
  /// index `start_cell` (taken modulo the cell count) and wraps.
  /// `workspace` is kWorkspaceBytes bytes aligned for a CellCorner that
  /// nothing else uses during the call; what it holds before and after means
  /// nothing. kInvalidArgument for an invalid view, an image larger than the
  /// build's maximum, a wrong occupancy size, null pointers with nonzero
  /// counts, a null workspace, capacity < 0, or before init(). On an error
  /// count is 0.
  Status detect(const GreyImageView& image, const std::uint8_t* occupied, int occupied_count,
                const PixelCoord* avoid, int avoid_count, int start_cell, Corner* out,
                int capacity, int& count, void* workspace, DetectionStats* stats = nullptr);

 private:
  CornerDetectorParams params_{};
  bool initialised_ = false;
};

}  // namespace didslam
