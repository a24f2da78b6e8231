// Which empty grid cells a frame's detection scans (SPEC §7 "Detection",
// beyond the paper): those whose content the camera's motion keeps in view
// longest, so the candidates found there live long enough to be promoted.
#pragma once

#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The image motion field at pixel (u, v) (Longuet-Higgins and Prazdny,
/// 1980), pixels per second: a static point of inverse depth rho (1/z in the
/// camera) seen by a camera moving at t_C (m/s) and turning at w_C (rad/s),
/// both in the camera frame. Pinhole: the ranking it serves needs the
/// direction and speed of the flow, not the lens's few per cent.
template <typename S>
Vec2<S> motionField(const CameraIntrinsics<S>& k, const Vec3<S>& t_C, const Vec3<S>& w_C, S rho,
                    S u, S v);

/// Seconds until the flow f (pixels per second, held constant) carries pixel
/// (u, v) within `margin` pixels of the image's edge; `cap_s` when that is
/// later, never (f = 0) or unknown (a NaN f). 0 when (u, v) is already
/// there.
template <typename S>
S dwellTime(const CameraIntrinsics<S>& k, const Vec2<S>& f, S u, S v, S margin, S cap_s);

/// What selectDetectionCells() needs to know of the camera and the grid.
template <typename S>
struct DetectionCellsInput {
  const CameraIntrinsics<S>* intrinsics = nullptr;
  Vec3<S> t_C = Vec3<S>::Zero();  ///< camera velocity in the camera frame, m/s
  Vec3<S> w_C = Vec3<S>::Zero();  ///< angular velocity in the camera frame, rad/s
  S rho = S(0);                   ///< the scene's inverse depth, 1/m (the map's median)
  int cell_px = 0, cols = 0, rows = 0;
  S margin_px = S(0);             ///< a corner's least distance from the edge
};

/// Seconds the motion of `in` keeps pixel uv in view, up to cap_s:
/// dwellTime of motionField there, with in.margin_px (the grid fields of
/// `in` are not read). What says a feature or candidate is about to leave.
template <typename S>
S dwellAt(const DetectionCellsInput<S>& in, const Vec2<S>& uv, S cap_s);

/// Leaves at most `budget` cells free (0) in `occupied` (cols x rows, 0 =
/// free, else taken): of the free cells, those whose centre stays in view
/// longest under the current motion (dwellTime, capped at kDwellCap_s and
/// ranked in kDwellBins steps), and among cells of one step the first in
/// raster order from `start_cell` (so a camera at rest scans what a plain
/// rotating raster would). Every other free cell is marked taken (1). No
/// heap; O(cells). kInvalidArgument, `occupied` untouched, for a null
/// intrinsics or occupied, a cell, cols or rows not positive, or a budget
/// below 0.
template <typename S>
Status selectDetectionCells(const DetectionCellsInput<S>& in, int budget, int start_cell,
                            std::uint8_t* occupied);

/// The dwell beyond which cells rank alike: two seconds is longer than any
/// candidate needs to reach its parallax or its wait (EngineParams).
constexpr double kDwellCap_s = 2.0;
constexpr int kDwellBins = 32;

}  // namespace didslam
