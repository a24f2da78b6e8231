// Shi–Tomasi corners over a grid (SPEC §7 "Detection"): the corners of
// rendered squares within 1 px, only in empty cells, strongest first, a
// patch apart, none in the border, bounded work, bad input.
#include <didslam/corner_detector.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <limits>

#include "frontend/frontend_images.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

TestImage gImg;
constexpr int W = 256;
constexpr int H = 192;
constexpr int kCell = 32;
constexpr int kCols = W / kCell;  // 8
constexpr int kRows = H / kCell;  // 6

struct Square {
  int x0, y0, side;
  std::uint8_t grey;
  int cell_x, cell_y;  // the cell that holds all four corners (-1: spans two)
};
// All four corners of most squares lie in one cell; the last pair straddles
// the boundary between cells (0, 5) and (1, 5); the first sits in the border.
const Square kSquares[] = {
    {0, 0, 4, 255, -1, -1},                      // corner at (3.5, 3.5): inside the border
    {1 * kCell + 8, 1 * kCell + 8, 16, 255, 1, 1},
    {3 * kCell + 8, 1 * kCell + 8, 16, 200, 3, 1},  // its cell is marked occupied
    {5 * kCell + 8, 2 * kCell + 8, 16, 160, 5, 2},
    {2 * kCell + 8, 3 * kCell + 8, 16, 120, 2, 3},
    {6 * kCell + 8, 4 * kCell + 8, 16, 90, 6, 4},
    {4 * kCell + 8, 4 * kCell + 8, 16, 230, 4, 4},
    {27, 5 * kCell + 10, 10, 100, -1, -1},        // corners at x 26.5 (cell 0) and 36.5 (cell 1)
};

void renderSquares() {
  gImg.resize(W, H);
  gImg.fill(0);
  for (const Square& s : kSquares) drawSquare(gImg, s.x0, s.y0, s.side, s.grey);
}

// Chebyshev distance from pixel (x, y) to the nearest true corner (the
// corners lie on pixel boundaries, e.g. x0 − 0.5).
double distanceToTrueCorner(int x, int y) {
  double best = 1e9;
  for (const Square& s : kSquares) {
    const double xs[] = {s.x0 - 0.5, s.x0 + s.side - 0.5};
    const double ys[] = {s.y0 - 0.5, s.y0 + s.side - 0.5};
    for (double cx : xs)
      for (double cy : ys) best = std::fmin(best, std::fmax(std::fabs(x - cx), std::fabs(y - cy)));
  }
  return best;
}

int cellOf(const Corner& c) { return (c.y_px / kCell) * kCols + c.x_px / kCell; }

CornerDetector gDetector;
std::uint8_t gOccupied[CornerDetector::kMaxCells];
CornerDetector::CellCorner gWorkspace[CornerDetector::kMaxCells];  // detect()'s workspace

}  // namespace

TEST_CASE("corners of rendered squares: within 1 px, empty cells only, strongest first") {
  renderSquares();
  CornerDetectorParams params;
  params.cell_size_px = kCell;
  params.max_cells_per_call = kCols * kRows;
  REQUIRE(gDetector.init(params) == Status::kOk);
  REQUIRE(gDetector.gridCols(W) == kCols);
  REQUIRE(gDetector.gridRows(H) == kRows);
  std::memset(gOccupied, 0, sizeof gOccupied);
  gOccupied[1 * kCols + 3] = 1;  // cell (3, 1) holds a feature

  Corner out[64];
  int count = -1;
  DetectionStats stats;
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 0, out, 64, count,
                           gWorkspace, &stats) == Status::kOk);
  CHECK(stats.cells_scanned == kCols * kRows - 1);
  CHECK(stats.corners_rejected >= 1);  // the straddling pair is closer than a patch
  REQUIRE(count >= 6);
  bool cellHit[kCols * kRows] = {};
  for (int i = 0; i < count; ++i) {
    const Corner& c = out[i];
    CAPTURE(c.x_px);
    CAPTURE(c.y_px);
    CHECK(distanceToTrueCorner(c.x_px, c.y_px) <= 1.0);
    CHECK(gOccupied[cellOf(c)] == 0);
    CHECK(c.x_px >= CornerDetector::kBorder_px);
    CHECK(c.y_px >= CornerDetector::kBorder_px);
    CHECK(c.x_px <= W - 1 - CornerDetector::kBorder_px);
    CHECK(c.y_px <= H - 1 - CornerDetector::kBorder_px);
    CHECK(c.score >= params.min_score);
    if (i > 0) CHECK(out[i - 1].score >= c.score);
    for (int j = 0; j < i; ++j) {
      const int d = std::max(std::abs(c.x_px - out[j].x_px), std::abs(c.y_px - out[j].y_px));
      CHECK(d >= Patch::kSize);
    }
    CHECK_FALSE(cellHit[cellOf(c)]);  // at most one per cell
    cellHit[cellOf(c)] = true;
  }
  // Every empty cell holding a square found it; the occupied one did not;
  // the border square's cell found nothing.
  for (const Square& s : kSquares)
    if (s.cell_x >= 0) CHECK(cellHit[s.cell_y * kCols + s.cell_x] == (gOccupied[s.cell_y * kCols + s.cell_x] == 0));
  CHECK_FALSE(cellHit[0]);
  // Strongest first: the brightest square's cell comes first, the dimmest
  // single square after the brighter ones.
  CHECK(cellOf(out[0]) == 1 * kCols + 1);
  CHECK(cellOf(out[1]) == 4 * kCols + 4);
  CHECK(cellOf(out[2]) == 2 * kCols + 5);
}

TEST_CASE("the caller's capacity, avoid list, cell budget and start cell are honoured") {
  renderSquares();
  CornerDetectorParams params;
  params.cell_size_px = kCell;
  params.max_cells_per_call = kCols * kRows;
  REQUIRE(gDetector.init(params) == Status::kOk);
  std::memset(gOccupied, 0, sizeof gOccupied);
  Corner all[64];
  int nAll = 0;
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 0, all, 64, nAll,
                           gWorkspace) == Status::kOk);
  REQUIRE(nAll >= 4);

  // K = 3: the three strongest.
  Corner out[3];
  int count = 0;
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 0, out, 3, count,
                           gWorkspace) == Status::kOk);
  REQUIRE(count == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(out[i].x_px == all[i].x_px);
    CHECK(out[i].y_px == all[i].y_px);
  }
  // Capacity 0: nothing, no error.
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 0, nullptr, 0,
                           count, gWorkspace) == Status::kOk);
  CHECK(count == 0);

  // An existing feature two pixels from the strongest corner suppresses it.
  const PixelCoord avoid[] = {{all[0].x_px + 2, all[0].y_px - 1}};
  Corner out2[64];
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, avoid, 1, 0, out2, 64, count,
                           gWorkspace) == Status::kOk);
  CHECK(count == nAll - 1);
  for (int i = 0; i < count; ++i)
    CHECK(std::max(std::abs(out2[i].x_px - avoid[0].x_px), std::abs(out2[i].y_px - avoid[0].y_px)) >=
          Patch::kSize);

  // A budget of 5 cells from cell 9: only cells 9..13 are scanned.
  params.max_cells_per_call = 5;
  REQUIRE(gDetector.init(params) == Status::kOk);
  DetectionStats stats;
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 9, out2, 64, count,
                           gWorkspace, &stats) == Status::kOk);
  CHECK(stats.cells_scanned == 5);
  // Cells 9 = (1, 1) and 11 = (3, 1) hold squares (255 and 200).
  REQUIRE(count == 2);
  CHECK(cellOf(out2[0]) == 9);
  CHECK(cellOf(out2[1]) == 11);
  // Start past the end wraps (modulo the cell count), negative too.
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 9 + 2 * kCols * kRows,
                           out2, 64, count, gWorkspace, &stats) == Status::kOk);
  CHECK(count == 2);
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, kCols * kRows, nullptr, 0, 9 - kCols * kRows,
                           out2, 64, count, gWorkspace, &stats) == Status::kOk);
  CHECK(count == 2);
}

TEST_CASE("flat and textured images; partial cells at the image edge") {
  CornerDetectorParams params;
  params.cell_size_px = 20;  // 256 / 20: a partial last column and row
  params.max_cells_per_call = 200;
  REQUIRE(gDetector.init(params) == Status::kOk);
  const int cols = gDetector.gridCols(W);
  const int rows = gDetector.gridRows(H);
  CHECK(cols == 13);
  CHECK(rows == 10);
  std::memset(gOccupied, 0, sizeof gOccupied);
  gImg.resize(W, H);
  gImg.fill(128);
  Corner out[200];
  int count = -1;
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, cols * rows, nullptr, 0, 0, out, 200, count,
                           gWorkspace) == Status::kOk);
  CHECK(count == 0);

  renderTexture(gImg, W, H, 12u);
  DetectionStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(gDetector.detect(gImg.view(), gOccupied, cols * rows, nullptr, 0, 0, out, 200, count,
                           gWorkspace, &stats) == Status::kOk);
  const auto t1 = std::chrono::steady_clock::now();
  CHECK(count > cols * rows / 2);
  for (int i = 0; i < count; ++i) {
    CHECK(out[i].x_px >= CornerDetector::kBorder_px);
    CHECK(out[i].x_px <= W - 1 - CornerDetector::kBorder_px);
    CHECK(out[i].y_px >= CornerDetector::kBorder_px);
    CHECK(out[i].y_px <= H - 1 - CornerDetector::kBorder_px);
    for (int j = 0; j < i; ++j)
      CHECK(std::max(std::abs(out[i].x_px - out[j].x_px), std::abs(out[i].y_px - out[j].y_px)) >=
            Patch::kSize);
  }
  const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  MESSAGE("textured " << W << "x" << H << ": " << count << " corners from " << stats.cells_scanned
                      << " cells, " << stats.pixels_scored << " responses, " << us << " us ("
                      << 1000.0 * us / stats.pixels_scored << " ns per response)");
}

namespace {

// The detector's result recomputed directly from its definition: each
// pixel's score from the nine gradient products of its 3x3 window (no
// running sums), each empty cell's strongest strict local maximum (the first
// in raster order among equals, neighbours before it strictly below, after
// it at most equal), then strongest first (ties: lower cell) a patch apart.
float directScore(const GreyImageView& v, int x, int y) {
  std::int32_t a = 0, b = 0, c = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const std::int32_t gx = std::int32_t(v.row(y + dy)[x + dx + 1]) - v.row(y + dy)[x + dx - 1];
      const std::int32_t gy = std::int32_t(v.row(y + dy + 1)[x + dx]) - v.row(y + dy - 1)[x + dx];
      a += gx * gx;
      c += gy * gy;
      b += gx * gy;
    }
  }
  const float fa = float(a), fc = float(c), fb = float(b);
  const float d = fa - fc;
  return 0.5f * (fa + fc - std::sqrt(d * d + 4.0f * fb * fb)) * (1.0f / 36.0f);
}

struct DirectCall {
  int cell = 32;
  float min_score = 25.0f;
  const std::uint8_t* occupied = nullptr;
  const PixelCoord* avoid = nullptr;
  int avoid_count = 0;
  int start_cell = 0;
  int max_cells = CornerDetector::kMaxCells;
};

int directDetect(const GreyImageView& v, const DirectCall& call, Corner* out, int capacity) {
  const int B = CornerDetector::kBorder_px;
  const int cell = call.cell;
  const int cols = (v.width + cell - 1) / cell, rows = (v.height + cell - 1) / cell;
  const int cells = cols * rows;
  static Corner best[CornerDetector::kMaxCells];
  static int cell_of[CornerDetector::kMaxCells];
  int n = 0, scanned = 0;
  // Cells in index order from start_cell, wrapping; occupied ones skipped,
  // and at most max_cells of those inside the border scanned.
  for (int k = 0; k < cells && scanned < call.max_cells; ++k) {
    const int idx = (call.start_cell + k) % cells;
    if (call.occupied[idx] != 0) continue;
    const int x0 = std::max((idx % cols) * cell, B), x1 = std::min((idx % cols + 1) * cell - 1, v.width - 1 - B);
    const int y0 = std::max((idx / cols) * cell, B), y1 = std::min((idx / cols + 1) * cell - 1, v.height - 1 - B);
    if (x0 > x1 || y0 > y1) continue;
    ++scanned;
    bool found = false;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const float s = directScore(v, x, y);
        if (!(s >= call.min_score) || !(s > 0.0f) || (found && !(s > best[n].score))) continue;
        bool peak = true;
        for (int dy = -1; dy <= 1 && peak; ++dy)
          for (int dx = -1; dx <= 1 && peak; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const float u = directScore(v, x + dx, y + dy);
            peak = (dy < 0 || (dy == 0 && dx < 0)) ? s > u : s >= u;
          }
        if (!peak) continue;
        best[n] = Corner{x, y, s};
        found = true;
      }
    }
    if (found) cell_of[n++] = idx;
  }
  static int order[CornerDetector::kMaxCells];
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order, order + n, [&](int i, int j) {
    return best[i].score != best[j].score ? best[i].score > best[j].score : cell_of[i] < cell_of[j];
  });
  auto chebyshev = [](int ax, int ay, int bx, int by) { return std::max(std::abs(ax - bx), std::abs(ay - by)); };
  int count = 0;
  for (int k = 0; k < n && count < capacity; ++k) {
    const Corner& c = best[order[k]];
    bool spaced = true;
    for (int j = 0; j < count && spaced; ++j)
      spaced = chebyshev(c.x_px, c.y_px, out[j].x_px, out[j].y_px) >= Patch::kSize;
    for (int j = 0; j < call.avoid_count && spaced; ++j)
      spaced = chebyshev(c.x_px, c.y_px, call.avoid[j].x_px, call.avoid[j].y_px) >= Patch::kSize;
    if (spaced) out[count++] = c;
  }
  return count;
}

// Squares of one grey on black: the four corners of a square score alike
// (ties), as do the pixels along its edges.
void renderTies(std::uint32_t seed) {
  gImg.resize(W, H);
  gImg.fill(0);
  std::uint32_t r = seed;
  auto next = [&r](int n) {
    r = r * 1664525u + 1013904223u;
    return int((r >> 8) % std::uint32_t(n));
  };
  for (int k = 0; k < 40; ++k) drawSquare(gImg, 4 + next(W - 24), 4 + next(H - 24), 4 + next(16), 200);
}

}  // namespace

TEST_CASE("the detector's corners and scores are those of its definition, computed directly") {
  // Textured images (two seeds) and squares that tie; cell sizes with and
  // without partial cells at the edge; every cell, then some occupied, an
  // avoid list, a start cell and a cell budget.
  int compared = 0, calls = 0;
  for (int image = 0; image < 4; ++image) {
    if (image < 2) {
      renderTexture(gImg, W, H, image == 0 ? 3u : 40u);
    } else {
      renderTies(image == 2 ? 7u : 11u);
    }
    for (const int cell : {16, 20, 32, 64}) {
      for (int variant = 0; variant < 2; ++variant) {
        CornerDetectorParams params;
        params.cell_size_px = cell;
        params.min_score = 25.0f;
        const int cells = ((W + cell - 1) / cell) * ((H + cell - 1) / cell);
        params.max_cells_per_call = variant == 0 ? CornerDetector::kMaxCells : cells / 2;
        REQUIRE(gDetector.init(params) == Status::kOk);
        REQUIRE(cells == gDetector.gridCols(W) * gDetector.gridRows(H));
        DirectCall call;
        call.cell = cell;
        call.min_score = params.min_score;
        call.max_cells = params.max_cells_per_call;
        std::memset(gOccupied, 0, sizeof gOccupied);
        static const PixelCoord kAvoid[] = {{40, 40}, {100, 70}, {200, 150}, {130, 20}};
        if (variant == 1) {
          for (int k = 0; k < cells; k += 3) gOccupied[k] = 1;
          call.avoid = kAvoid;
          call.avoid_count = 4;
          call.start_cell = cells / 3;
        }
        call.occupied = gOccupied;
        static Corner got[CornerDetector::kMaxCells], want[CornerDetector::kMaxCells];
        int n_got = -1;
        REQUIRE(gDetector.detect(gImg.view(), gOccupied, cells, call.avoid, call.avoid_count,
                                 call.start_cell, got, CornerDetector::kMaxCells, n_got,
                                 gWorkspace) == Status::kOk);
        const int n_want = directDetect(gImg.view(), call, want, CornerDetector::kMaxCells);
        CHECK(n_got > 3);
        REQUIRE(n_got == n_want);
        ++calls;
        for (int i = 0; i < n_got; ++i) {
          CHECK(got[i].x_px == want[i].x_px);
          CHECK(got[i].y_px == want[i].y_px);
#if defined(__x86_64__) && !defined(__FMA__)
          // The same integers and the same float expression, rounded alike.
          CHECK(got[i].score == want[i].score);
#else
          // A fused multiply-add (armhf, aarch64) may round the two apart.
          CHECK(got[i].score == doctest::Approx(want[i].score).epsilon(1e-6));
#endif
          ++compared;
        }
      }
    }
  }
  CHECK(calls == 32);
  CHECK(compared > 200);
}

TEST_CASE("corner detector bad input gives a status") {
  CornerDetector fresh;
  renderSquares();
  std::memset(gOccupied, 0, sizeof gOccupied);
  Corner out[8];
  int count = 7;
  CHECK(fresh.detect(gImg.view(), gOccupied, 48, nullptr, 0, 0, out, 8, count, gWorkspace) ==
        Status::kInvalidArgument);  // before init()
  CHECK(count == 0);

  CornerDetectorParams params;
  params.cell_size_px = CornerDetector::kMinCellSize_px - 1;
  CHECK(fresh.init(params) == Status::kInvalidArgument);
  params.cell_size_px = CornerDetector::kMaxCellSize_px + 1;
  CHECK(fresh.init(params) == Status::kInvalidArgument);
  params = CornerDetectorParams{};
  params.min_score = -1.0f;
  CHECK(fresh.init(params) == Status::kInvalidArgument);
  params.min_score = std::numeric_limits<float>::quiet_NaN();
  CHECK(fresh.init(params) == Status::kInvalidArgument);
  params = CornerDetectorParams{};
  params.max_cells_per_call = 0;
  CHECK(fresh.init(params) == Status::kInvalidArgument);
  CHECK_FALSE(fresh.initialised());

  params = CornerDetectorParams{};
  params.cell_size_px = kCell;
  REQUIRE(fresh.init(params) == Status::kOk);
  const int n = kCols * kRows;
  GreyImageView bad = gImg.view();
  bad.data = nullptr;
  CHECK(fresh.detect(bad, gOccupied, n, nullptr, 0, 0, out, 8, count,
                     gWorkspace) == Status::kInvalidArgument);
  bad = gImg.view();
  bad.width = 0;
  CHECK(fresh.detect(bad, gOccupied, 0, nullptr, 0, 0, out, 8, count,
                     gWorkspace) == Status::kInvalidArgument);
  bad = gImg.view();
  bad.stride = bad.width - 1;
  CHECK(fresh.detect(bad, gOccupied, n, nullptr, 0, 0, out, 8, count,
                     gWorkspace) == Status::kInvalidArgument);
  bad = gImg.view();
  bad.width = ConfigF::kMaxImageWidth + 1;  // larger than the build allows (not read)
  bad.stride = bad.width;
  CHECK(fresh.detect(bad, gOccupied, fresh.gridCols(bad.width) * kRows, nullptr, 0, 0, out, 8,
                     count, gWorkspace) == Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), nullptr, n, nullptr, 0, 0, out, 8, count, gWorkspace) ==
        Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), gOccupied, n - 1, nullptr, 0, 0, out, 8, count, gWorkspace) ==
        Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), gOccupied, n, nullptr, 2, 0, out, 8, count, gWorkspace) ==
        Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), gOccupied, n, nullptr, 0, 0, nullptr, 8, count, gWorkspace) ==
        Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), gOccupied, n, nullptr, 0, 0, out, -1, count, gWorkspace) ==
        Status::kInvalidArgument);
  CHECK(fresh.detect(gImg.view(), gOccupied, n, nullptr, 0, 0, out, 8, count, nullptr) ==
        Status::kInvalidArgument);
  // An image smaller than the border: a valid call that finds nothing.
  GreyImageView small = gImg.view();
  small.width = 2 * CornerDetector::kBorder_px;
  small.height = 2 * CornerDetector::kBorder_px;
  CHECK(fresh.detect(small, gOccupied, 1, nullptr, 0, 0, out, 8, count, gWorkspace) == Status::kOk);
  CHECK(count == 0);
}
