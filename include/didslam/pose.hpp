// Pose and reference point: the small value types shared by the metric start,
// the synthetic camera and the engine's output (SPEC §1, §9, §10).
#pragma once

#include <didslam/types.hpp>

namespace didslam {

/// T_WC: camera centre r_WC in W (metres) and orientation q_WC (Hamilton,
/// w x y z, unit), with p_W = R(q_WC) p_C + r_WC.
template <typename S>
struct Pose {
  Vec3<S> r_WC = Vec3<S>::Zero();
  Quat<S> q_WC = Quat<S>(S(1), S(0), S(0), S(0));
};

/// A point of known world position and its pixel in the first frame — the
/// input of the metric initialisation (SPEC §9: `X Y Z u v`).
template <typename S>
struct ReferencePoint {
  Vec3<S> X_W = Vec3<S>::Zero();   ///< metres, in W
  Vec2<S> uv = Vec2<S>::Zero();    ///< pixels, distorted (as seen)
};

}  // namespace didslam
