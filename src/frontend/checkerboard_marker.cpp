// The checkerboard as a start marker (checkerboard_marker.hpp): the frame's
// dark quadrilaterals linked where their corners meet, placed on one
// lattice, and the set that is the whole board named by its corner colours.
#include <didslam/checkerboard_marker.hpp>

#include <cmath>

namespace didslam {

namespace {

// A square's corners, clockwise on screen, as lattice offsets from its
// cell's top-left: top-left, top-right, bottom-right, bottom-left.
constexpr int kOffX[4] = {0, 1, 1, 0};
constexpr int kOffY[4] = {0, 0, 1, 1};

int offsetIndex(int ox, int oy) { return oy == 0 ? ox : 3 - ox; }

// The four turns of the lattice (no mirror: the trace keeps the squares'
// handedness): board point = R (lattice point), R = [[a, b], [c, d]].
constexpr int kTurnA[4] = {1, 0, -1, 0};
constexpr int kTurnB[4] = {0, -1, 0, 1};
constexpr int kTurnC[4] = {0, 1, 0, -1};
constexpr int kTurnD[4] = {1, 0, -1, 0};

}  // namespace

template <typename S>
Status CheckerboardDetector<S>::init(const CameraModel<S>& camera, const CheckerboardParams& params) {
  if (params.squares_x < 3 || params.squares_y < 3 || params.squares_x > kMaxSquaresPerSide ||
      params.squares_y > kMaxSquaresPerSide || (params.squares_x + params.squares_y) % 2 == 0)
    return Status::kInvalidArgument;
  QuadScanParams scan;
  scan.min_side_px = params.min_side_px;
  scan.min_contrast = params.min_contrast;
  scan.max_edge_rms_px = params.max_edge_rms_px;
  scan.max_trace_steps = params.max_trace_steps;
  scan.dark_percent = params.dark_percent;
  scan.edge_reach = 0.3f;  // a neighbour square a whole side deep either way
  const Status st = scan_.init(camera, scan);
  if (st != Status::kOk) return st;
  params_ = params;
  return Status::kOk;
}

// Corner k of quad q meets corner l of quad p when they are within a quarter
// of the smaller square's side: the two black squares at an inner corner.
// Each corner meets at most one other (the nearest). Returns the links.
template <typename S>
int CheckerboardDetector<S>::linkCorners() {
  int links = 0;
  for (int q = 0; q < n_quads_; ++q)
    for (int k = 0; k < 4; ++k) link_quad_[q][k] = -1;
  for (int q = 0; q < n_quads_; ++q) {
    for (int k = 0; k < 4; ++k) {
      if (link_quad_[q][k] >= 0) continue;
      int best_p = -1, best_l = -1;
      S best_d2 = S(0);
      for (int p = q + 1; p < n_quads_; ++p) {
        const S tolerance = S(0.25f * (quads_[q].side_px < quads_[p].side_px ? quads_[q].side_px : quads_[p].side_px));
        for (int l = 0; l < 4; ++l) {
          if (link_quad_[p][l] >= 0) continue;
          const S d2 = (quads_[q].corner_uv[k] - quads_[p].corner_uv[l]).squaredNorm();
          if (d2 < tolerance * tolerance && (best_p < 0 || d2 < best_d2)) {
            best_p = p;
            best_l = l;
            best_d2 = d2;
          }
        }
      }
      if (best_p < 0) continue;
      link_quad_[q][k] = static_cast<std::int16_t>(best_p);
      link_corner_[q][k] = static_cast<std::int8_t>(best_l);
      link_quad_[best_p][best_l] = static_cast<std::int16_t>(q);
      link_corner_[best_p][best_l] = static_cast<std::int8_t>(k);
      ++links;
    }
  }
  return links;
}

// Breadth first from `seed`: a square whose corner k, at lattice offset o
// from its cell, meets corner l of another puts that one in the diagonal
// cell with the meeting point at offset (1, 1) - o. Returns the squares
// placed, or -1 when two paths place a square differently (not one board).
template <typename S>
int CheckerboardDetector<S>::placeFrom(int seed, int mark) {
  placed_[seed] = Placed{0, 0, 0};
  set_of_[seed] = static_cast<std::int16_t>(mark);
  int head = 0, tail = 0, count = 1;
  queue_[tail++] = static_cast<std::int16_t>(seed);
  bool consistent = true;
  while (head < tail) {
    const int q = queue_[head++];
    const Placed& pq = placed_[q];
    for (int k = 0; k < 4; ++k) {
      const int p = link_quad_[q][k];
      if (p < 0) continue;
      const int oq = (k - pq.rotation + 4) & 3;
      const int ox = 1 - kOffX[oq], oy = 1 - kOffY[oq];
      const Placed want{pq.cx + kOffX[oq] - ox, pq.cy + kOffY[oq] - oy,
                        (link_corner_[q][k] - offsetIndex(ox, oy) + 4) & 3};
      if (placed_[p].rotation < 0) {
        placed_[p] = want;
        set_of_[p] = static_cast<std::int16_t>(mark);
        queue_[tail++] = static_cast<std::int16_t>(p);
        ++count;
      } else if (placed_[p].cx != want.cx || placed_[p].cy != want.cy || placed_[p].rotation != want.rotation) {
        consistent = false;
      }
    }
  }
  return consistent ? count : -1;
}

// The set `mark` as the board: of the lattice's four turns, the one that
// puts every square inside the board's squares_x by squares_y with the
// black ones where (x + y) is even; then each inner corner the mean of the
// two squares' corners there.
template <typename S>
bool CheckerboardDetector<S>::boardFrom(int mark, int count, CheckerboardDetection<S>* out) {
  const int nx = params_.squares_x, ny = params_.squares_y;
  if (count != (nx * ny + 1) / 2) return false;
  for (int turn = 0; turn < 4; ++turn) {
    // The turned cells' corner box: each cell's turned corners' minimum.
    int min_x = 1 << 20, min_y = 1 << 20;
    for (int q = 0; q < n_quads_; ++q) {
      if (set_of_[q] != mark) continue;
      for (int c = 0; c < 4; ++c) {
        const int lx = placed_[q].cx + kOffX[c], ly = placed_[q].cy + kOffY[c];
        const int bx = kTurnA[turn] * lx + kTurnB[turn] * ly, by = kTurnC[turn] * lx + kTurnD[turn] * ly;
        min_x = bx < min_x ? bx : min_x;
        min_y = by < min_y ? by : min_y;
      }
    }
    bool fits = true;
    for (int q = 0; q < n_quads_ && fits; ++q) {
      if (set_of_[q] != mark) continue;
      // The board cell: the turned top-left corner of the lattice cell,
      // less one where the turn sends the cell to the left of or above it.
      int cell_x = 1 << 20, cell_y = 1 << 20;
      for (int c = 0; c < 4; ++c) {
        const int lx = placed_[q].cx + kOffX[c], ly = placed_[q].cy + kOffY[c];
        const int bx = kTurnA[turn] * lx + kTurnB[turn] * ly - min_x;
        const int by = kTurnC[turn] * lx + kTurnD[turn] * ly - min_y;
        cell_x = bx < cell_x ? bx : cell_x;
        cell_y = by < cell_y ? by : cell_y;
      }
      fits = cell_x < nx && cell_y < ny && (cell_x + cell_y) % 2 == 0;
    }
    if (!fits) continue;
    // Each inner corner from the squares that meet there.
    const int ix = nx - 1, iy = ny - 1;
    Vec2<S>* sum = corner_sum_;
    std::uint8_t* seen = corner_seen_;
    for (int i = 0; i < ix * iy; ++i) {
      sum[i] = Vec2<S>::Zero();
      seen[i] = 0;
    }
    float worst = 0.0f, smallest_side = 1e30f;
    for (int q = 0; q < n_quads_; ++q) {
      if (set_of_[q] != mark) continue;
      smallest_side = quads_[q].side_px < smallest_side ? quads_[q].side_px : smallest_side;
      for (int k = 0; k < 4; ++k) {
        const int o = (k - placed_[q].rotation + 4) & 3;
        const int lx = placed_[q].cx + kOffX[o], ly = placed_[q].cy + kOffY[o];
        const int bx = kTurnA[turn] * lx + kTurnB[turn] * ly - min_x;
        const int by = kTurnC[turn] * lx + kTurnD[turn] * ly - min_y;
        if (bx < 1 || by < 1 || bx >= nx || by >= ny) continue;  // on the board's rim
        const int at = (by - 1) * ix + (bx - 1);
        if (seen[at] == 1)
          worst = std::fmax(worst, float((sum[at] - quads_[q].corner_uv[k]).norm()));
        sum[at] += quads_[q].corner_uv[k];
        ++seen[at];
      }
    }
    for (int i = 0; i < ix * iy; ++i)
      if (seen[i] != 2) return false;  // every inner corner is where two black squares meet
    // Two squares that place each other through other corners but disagree
    // on this one by a quarter of a side are not one board's.
    if (worst > 0.25f * smallest_side) return false;
    for (int i = 0; i < ix * iy; ++i) out->corner_uv[i] = sum[i] * S(0.5);
    out->inner_x = ix;
    out->inner_y = iy;
    out->worst_disagreement_px = worst;
    return true;
  }
  return false;
}

template <typename S>
Status CheckerboardDetector<S>::detect(const GreyImageView& image, CheckerboardDetection<S>* out) {
  largest_set_ = 0;
  if (out == nullptr) return Status::kInvalidArgument;
  Status st = scan_.start(image);
  if (st != Status::kOk) return st;
  n_quads_ = 0;
  dropped_quads_ = 0;
  Quad<S> quad;
  while ((st = scan_.next(&quad)) == Status::kOk) {
    if (n_quads_ < kMaxQuads) quads_[n_quads_++] = quad;
    else ++dropped_quads_;
  }
  // A budget run out may have left the board among the quads kept.
  const Status scan_end = st;
  linkCorners();
  for (int q = 0; q < n_quads_; ++q) {
    placed_[q].rotation = -1;
    set_of_[q] = -1;
  }
  for (int q = 0; q < n_quads_; ++q) {
    if (placed_[q].rotation >= 0) continue;
    const int count = placeFrom(q, q);
    if (count < 0) continue;
    largest_set_ = count > largest_set_ ? count : largest_set_;
    if (boardFrom(q, count, out)) return Status::kOk;
  }
  return scan_end == Status::kBudgetExhausted ? scan_end : Status::kNotFound;
}

template <typename S>
Status checkerboardReferencePoints(const CheckerboardDetection<S>& board, S square_m, ReferencePoint<S> out[4]) {
  if (out == nullptr || !(square_m > S(0)) || !std::isfinite(square_m) || board.inner_x < 2 || board.inner_y < 2)
    return Status::kInvalidArgument;
  const int ix[4] = {0, board.inner_x - 1, board.inner_x - 1, 0};
  const int iy[4] = {0, 0, board.inner_y - 1, board.inner_y - 1};
  for (int k = 0; k < 4; ++k) {
    out[k].X_W = Vec3<S>(S(ix[k]) * square_m, S(iy[k]) * square_m, S(0));
    out[k].uv = board.at(ix[k], iy[k]);
  }
  return Status::kOk;
}

template class CheckerboardDetector<float>;
template class CheckerboardDetector<double>;
template Status checkerboardReferencePoints<float>(const CheckerboardDetection<float>&, float,
                                                   ReferencePoint<float>[4]);
template Status checkerboardReferencePoints<double>(const CheckerboardDetection<double>&, double,
                                                    ReferencePoint<double>[4]);

}  // namespace didslam
