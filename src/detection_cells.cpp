// The cells a detection scans, ranked by how long the motion keeps them in
// view (detection_cells.hpp).
#include <didslam/detection_cells.hpp>

#include <cmath>

namespace didslam {

template <typename S>
Vec2<S> motionField(const CameraIntrinsics<S>& k, const Vec3<S>& t_C, const Vec3<S>& w_C, S rho,
                    S u, S v) {
  // A static point p_C moves as dp_C/dt = -w_C x p_C - t_C; its normalised
  // coordinates x = X/Z, y = Y/Z then move as below (divide by Z, use rho).
  const S x = (u - k.cx) / k.fx, y = (v - k.cy) / k.fy;
  const S dx = rho * (x * t_C(2) - t_C(0)) + x * y * w_C(0) - (S(1) + x * x) * w_C(1) + y * w_C(2);
  const S dy = rho * (y * t_C(2) - t_C(1)) + (S(1) + y * y) * w_C(0) - x * y * w_C(1) - x * w_C(2);
  return Vec2<S>(k.fx * dx, k.fy * dy);
}

template <typename S>
S dwellTime(const CameraIntrinsics<S>& k, const Vec2<S>& f, S u, S v, S margin, S cap_s) {
  const S lo[2] = {margin, margin};
  const S hi[2] = {S(k.width - 1) - margin, S(k.height - 1) - margin};
  const S p[2] = {u, v};
  S t = cap_s;
  for (int a = 0; a < 2; ++a) {
    if (p[a] <= lo[a] || p[a] >= hi[a]) return S(0);
    // Time to the edge the flow heads for; cap_s * |f| bounds the distance,
    // so no division by a vanishing flow.
    const S room = f(a) > S(0) ? hi[a] - p[a] : p[a] - lo[a];
    const S speed = std::fabs(f(a));
    if (room < t * speed) t = room / speed;
  }
  return t;
}

template <typename S>
S dwellAt(const DetectionCellsInput<S>& in, const Vec2<S>& uv, S cap_s) {
  const Vec2<S> f = motionField(*in.intrinsics, in.t_C, in.w_C, in.rho, uv(0), uv(1));
  return dwellTime(*in.intrinsics, f, uv(0), uv(1), in.margin_px, cap_s);
}

template <typename S>
Status selectDetectionCells(const DetectionCellsInput<S>& in, int budget, int start_cell,
                            std::uint8_t* occupied) {
  if (in.intrinsics == nullptr || occupied == nullptr || in.cell_px <= 0 || in.cols <= 0 ||
      in.rows <= 0 || budget < 0)
    return Status::kInvalidArgument;
  const int cells = in.cols * in.rows;
  const CameraIntrinsics<S>& k = *in.intrinsics;
  // A cell's centre, kept inside the margin on every side (a partial last
  // row or column, a margin wider than half a cell): it ranks by where its
  // corners can be.
  const S lo = in.margin_px + S(1);
  const S hi_u = S(k.width - 1) - in.margin_px - S(1);
  const S hi_v = S(k.height - 1) - in.margin_px - S(1);
  // Pass 1: each free cell's step, 1 (longest dwell) .. kDwellBins, kept in
  // `occupied` itself (taken cells are marked 255 meanwhile); a histogram.
  constexpr std::uint8_t kTaken = 255;
  int count[kDwellBins + 1] = {};
  const S cap = S(kDwellCap_s);
  for (int idx = 0; idx < cells; ++idx) {
    if (occupied[idx] != 0) {
      occupied[idx] = kTaken;
      continue;
    }
    // The flow at the cell's centre, the time from the centre kept inside.
    const S u = (S(idx % in.cols) + S(0.5)) * S(in.cell_px);
    const S v = (S(idx / in.cols) + S(0.5)) * S(in.cell_px);
    const Vec2<S> f = motionField(k, in.t_C, in.w_C, in.rho, u, v);
    const S t = dwellTime(k, f, std::fmax(lo, std::fmin(hi_u, u)), std::fmax(lo, std::fmin(hi_v, v)),
                          in.margin_px, cap);
    // t = cap -> step 1; t = 0 -> step kDwellBins. A NaN motion gives every
    // cell the cap (dwellTime's comparisons fail), so all rank alike: the
    // raster order; a NaN t would rank last.
    int step = kDwellBins;
    const S scaled = (cap - t) / cap * S(kDwellBins);
    if (scaled >= S(0) && scaled < S(kDwellBins)) step = 1 + int(scaled);
    occupied[idx] = std::uint8_t(step);
    ++count[step];
  }
  // The step at which the budget runs out, and how many of that step fit.
  int threshold = kDwellBins + 1, room_at_threshold = 0, before = 0;
  for (int s = 1; s <= kDwellBins; ++s) {
    if (before + count[s] >= budget) {
      threshold = s;
      room_at_threshold = budget - before;
      break;
    }
    before += count[s];
  }
  // Pass 2: free the cells of steps below the threshold, and of the
  // threshold's step the first room_at_threshold from start_cell.
  const int start = ((start_cell % cells) + cells) % cells;
  for (int i = 0; i < cells; ++i) {
    const int idx = (start + i) % cells;
    const int step = occupied[idx];
    bool keep = false;
    if (step != kTaken) {
      if (step < threshold) keep = true;
      else if (step == threshold && room_at_threshold > 0) {
        keep = true;
        --room_at_threshold;
      }
    }
    occupied[idx] = keep ? 0 : 1;
  }
  return Status::kOk;
}

#define DIDSLAM_INSTANTIATE(S)                                                                     \
  template Vec2<S> motionField<S>(const CameraIntrinsics<S>&, const Vec3<S>&, const Vec3<S>&, S, S, \
                                  S);                                                              \
  template S dwellTime<S>(const CameraIntrinsics<S>&, const Vec2<S>&, S, S, S, S);                 \
  template S dwellAt<S>(const DetectionCellsInput<S>&, const Vec2<S>&, S);                          \
  template Status selectDetectionCells<S>(const DetectionCellsInput<S>&, int, int, std::uint8_t*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
