// Shi–Tomasi corners over a grid of empty cells (SPEC §7 "Detection"); why
// Shi–Tomasi rather than FAST is in corner_detector.hpp.
//
// Per cell the score is computed row by row with running sums, so the
// workspace is a few rows (< 2 KiB of stack) whatever the cell size:
//   gradients   g_x = I(x+1, y) − I(x−1, y), g_y = I(x, y+1) − I(x, y−1)
//   tensor      [Σ g_x², Σ g_x g_y; Σ g_x g_y, Σ g_y²] over the 3x3 window,
//               as column sums updated by one row in, one row out, then
//               each pixel's three columns summed (exact 32-bit integers;
//               each pixel on its own, so the loops vectorise — that and
//               the 16-bit gradients took a relocalisation attempt's
//               detection from 13.6 to 9.7 M instructions, docs/results.md)
//   score       λ_min = (a + c − sqrt((a − c)² + 4 b²)) / 2, divided by
//               4 · 9 (central differences are twice the gradient; the
//               mean over the window) to read in (grey levels / pixel)².
// Non-maximum suppression needs each pixel's 3x3 neighbours, so the score
// is computed over the cell plus a one-pixel halo and kept for three rows.
#include <didslam/corner_detector.hpp>

#include <algorithm>
#include <cmath>
#include <new>

namespace didslam {

namespace {

constexpr int kR = CornerDetector::kWindowRadius_px;
constexpr int kRespCols = CornerDetector::kMaxCellSize_px + 2;  // cell + halo
constexpr int kProdCols = kRespCols + 2 * kR;                   // + window
constexpr float kScoreScale = 1.0f / float(4 * (2 * kR + 1) * (2 * kR + 1));

// The gradient products of one image row, columns [x0, x0 + n).
struct RowProducts {
  std::int32_t xx[kProdCols];
  std::int32_t yy[kProdCols];
  std::int32_t xy[kProdCols];
};

// Computes row y's products into p and adds them to the column sums, after
// taking out what p held (the row leaving the window, when `replace`): each
// row's gradients are computed once, not once entering and again leaving
// (exact integers, so the sums are the same either way). Three plain loops
// over restrict pointers, so that the compiler vectorises each.
inline void slideInRow(const GreyImageView& image, int y, int x0, int n, bool replace,
                       RowProducts& p, std::int32_t* __restrict cxx, std::int32_t* __restrict cyy,
                       std::int32_t* __restrict cxy) {
  std::int32_t* __restrict pxx = p.xx;
  std::int32_t* __restrict pyy = p.yy;
  std::int32_t* __restrict pxy = p.xy;
  if (replace) {
    for (int i = 0; i < n; ++i) {
      cxx[i] -= pxx[i];
      cyy[i] -= pyy[i];
      cxy[i] -= pxy[i];
    }
  }
  const std::uint8_t* __restrict up = image.row(y - 1) + x0;
  const std::uint8_t* __restrict mid = image.row(y) + x0;
  const std::uint8_t* __restrict down = image.row(y + 1) + x0;
  for (int i = 0; i < n; ++i) {
    // |g| <= 255 fits 16 bits: a 16 x 16 -> 32-bit multiply, which SIMD has.
    const std::int16_t gx = std::int16_t(std::int16_t(mid[i + 1]) - std::int16_t(mid[i - 1]));
    const std::int16_t gy = std::int16_t(std::int16_t(down[i]) - std::int16_t(up[i]));
    pxx[i] = std::int32_t(gx) * std::int32_t(gx);
    pyy[i] = std::int32_t(gy) * std::int32_t(gy);
    pxy[i] = std::int32_t(gx) * std::int32_t(gy);
  }
  for (int i = 0; i < n; ++i) {
    cxx[i] += pxx[i];
    cyy[i] += pyy[i];
    cxy[i] += pxy[i];
  }
}

// Scores row y of the response region [rx0, rx0 + n) into resp[0 .. n): the
// window's sums along the row from the column sums (exact integers), then
// lambda_min, each pixel on its own so the loop vectorises.
inline void scoreRow(const std::int32_t* __restrict cxx, const std::int32_t* __restrict cyy,
                     const std::int32_t* __restrict cxy, int n, float* __restrict resp) {
  for (int i = 0; i < n; ++i) {
    std::int32_t a = 0, c = 0, b = 0;
    for (int k = 0; k <= 2 * kR; ++k) {
      a += cxx[i + k];
      c += cyy[i + k];
      b += cxy[i + k];
    }
    const float fa = float(a);
    const float fc = float(c);
    const float fb = float(b);
    const float d = fa - fc;
    resp[i] = 0.5f * (fa + fc - std::sqrt(d * d + 4.0f * fb * fb)) * kScoreScale;
  }
}

// The strongest local maximum of the score in the pixel rectangle
// [px0, px1] x [py0, py1] (already inside the border). False when none
// reaches min_score.
bool bestInCell(const GreyImageView& image, int px0, int px1, int py0, int py1, float min_score,
                Corner& best, int& pixels_scored) {
  const int rx0 = px0 - 1;
  const int ry0 = py0 - 1;
  const int ry1 = py1 + 1;
  const int nResp = px1 - px0 + 3;
  const int nProd = nResp + 2 * kR;
  const int cx0 = rx0 - kR;  // first product column

  std::int32_t cxx[kProdCols] = {};
  std::int32_t cyy[kProdCols] = {};
  std::int32_t cxy[kProdCols] = {};
  float ring[3][kRespCols];
  // The window's 2 kR + 1 rows of products, row y in slot y mod (2 kR + 1):
  // the row entering takes the slot of the row leaving.
  constexpr int kWindowRows = 2 * kR + 1;
  RowProducts rows[kWindowRows];
  auto slot = [](int y) { return ((y % kWindowRows) + kWindowRows) % kWindowRows; };

  for (int y = ry0 - kR; y <= ry0 + kR; ++y)
    slideInRow(image, y, cx0, nProd, false, rows[slot(y)], cxx, cyy, cxy);

  bool found = false;
  for (int y = ry0; y <= ry1; ++y) {
    const int yi = y - ry0;
    if (yi > 0) {
      // Slide the window down one row: y + kR in, y - kR - 1 (same slot) out.
      slideInRow(image, y + kR, cx0, nProd, true, rows[slot(y + kR)], cxx, cyy, cxy);
    }
    scoreRow(cxx, cyy, cxy, nResp, ring[yi % 3]);
    pixels_scored += nResp;
    if (yi < 2) continue;
    // Non-maximum suppression of row y − 1: strictly above the neighbours
    // that come before it in raster order, at least equal to those after,
    // so a plateau yields exactly one maximum.
    const float* prev = ring[(yi - 2) % 3];
    const float* cur = ring[(yi - 1) % 3];
    const float* next = ring[yi % 3];
    for (int i = 1; i <= nResp - 2; ++i) {
      const float v = cur[i];
      if (!(v >= min_score) || !(v > 0.0f)) continue;
      if (found && !(v > best.score)) continue;
      if (!(v > prev[i - 1] && v > prev[i] && v > prev[i + 1] && v > cur[i - 1])) continue;
      if (!(v >= cur[i + 1] && v >= next[i - 1] && v >= next[i] && v >= next[i + 1])) continue;
      best.x_px = rx0 + i;
      best.y_px = y - 1;
      best.score = v;
      found = true;
    }
  }
  return found;
}

int chebyshev(int ax, int ay, int bx, int by) {
  const int dx = ax > bx ? ax - bx : bx - ax;
  const int dy = ay > by ? ay - by : by - ay;
  return dx > dy ? dx : dy;
}

}  // namespace

Status CornerDetector::init(const CornerDetectorParams& params) {
  if (params.cell_size_px < kMinCellSize_px || params.cell_size_px > kMaxCellSize_px ||
      !std::isfinite(params.min_score) || params.min_score < 0.0f || params.max_cells_per_call < 1 ||
      params.max_cells_per_call > kMaxCells)
    return Status::kInvalidArgument;
  params_ = params;
  initialised_ = true;
  return Status::kOk;
}

int CornerDetector::gridCols(int width_px) const {
  return width_px <= 0 ? 0 : (width_px + params_.cell_size_px - 1) / params_.cell_size_px;
}

int CornerDetector::gridRows(int height_px) const {
  return height_px <= 0 ? 0 : (height_px + params_.cell_size_px - 1) / params_.cell_size_px;
}

Status CornerDetector::detect(const GreyImageView& image, const std::uint8_t* occupied,
                              int occupied_count, const PixelCoord* avoid, int avoid_count,
                              int start_cell, Corner* out, int capacity, int& count,
                              void* workspace, DetectionStats* stats) {
  count = 0;
  if (stats != nullptr) *stats = DetectionStats{};
  if (!initialised_ || !image.valid() || image.width > ConfigF::kMaxImageWidth ||
      image.height > ConfigF::kMaxImageHeight || occupied == nullptr || capacity < 0 ||
      (capacity > 0 && out == nullptr) || avoid_count < 0 || (avoid_count > 0 && avoid == nullptr) ||
      workspace == nullptr)
    return Status::kInvalidArgument;
  const int cols = gridCols(image.width);
  const int rows = gridRows(image.height);
  const int cells = cols * rows;
  if (occupied_count != cells) return Status::kInvalidArgument;

  const int cell = params_.cell_size_px;
  const int bx0 = kBorder_px;
  const int bx1 = image.width - 1 - kBorder_px;
  const int by0 = kBorder_px;
  const int by1 = image.height - 1 - kBorder_px;
  DetectionStats st;
  // The best corner of each scanned cell, before ranking, at most one per
  // cell: objects created in the caller's storage.
  CellCorner* const found = static_cast<CellCorner*>(workspace);
  int nFound = 0;
  if (bx0 <= bx1 && by0 <= by1 && capacity > 0) {
    const int start = ((start_cell % cells) + cells) % cells;
    for (int k = 0; k < cells && st.cells_scanned < params_.max_cells_per_call; ++k) {
      const int idx = (start + k) % cells;
      if (occupied[idx] != 0) continue;
      const int cxi = idx % cols;
      const int cyi = idx / cols;
      const int px0 = std::max(cxi * cell, bx0);
      const int px1 = std::min((cxi + 1) * cell - 1, bx1);
      const int py0 = std::max(cyi * cell, by0);
      const int py1 = std::min((cyi + 1) * cell - 1, by1);
      if (px0 > px1 || py0 > py1) continue;  // the cell lies in the border
      ++st.cells_scanned;
      Corner c;
      if (bestInCell(image, px0, px1, py0, py1, params_.min_score, c, st.pixels_scored)) {
        ::new (static_cast<void*>(found + nFound))
            CellCorner{c.score, std::uint16_t(c.x_px), std::uint16_t(c.y_px)};
        ++nFound;
      }
    }
  }
  st.corners_found = nFound;

  // Strongest first; the cell index (each cell holds at most one corner, and
  // its pixel gives its cell) makes the order total, so the result does not
  // depend on the sort's algorithm.
  auto cellOf = [cell, cols](const CellCorner& a) {
    return (int(a.y_px) / cell) * cols + int(a.x_px) / cell;
  };
  std::sort(found, found + nFound, [&cellOf](const CellCorner& a, const CellCorner& b) {
    if (a.score != b.score) return a.score > b.score;
    return cellOf(a) < cellOf(b);
  });
  for (int i = 0; i < nFound && count < capacity; ++i) {
    const Corner c{int(found[i].x_px), int(found[i].y_px), found[i].score};
    bool spaced = true;
    for (int j = 0; j < count && spaced; ++j)
      spaced = chebyshev(c.x_px, c.y_px, out[j].x_px, out[j].y_px) >= Patch::kSize;
    for (int j = 0; j < avoid_count && spaced; ++j)
      spaced = chebyshev(c.x_px, c.y_px, avoid[j].x_px, avoid[j].y_px) >= Patch::kSize;
    if (spaced) out[count++] = c;
  }
  st.corners_rejected = nFound - count;
  if (stats != nullptr) *stats = st;
  return Status::kOk;
}

}  // namespace didslam
