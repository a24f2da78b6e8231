// Measurement model of an inverse-depth feature (SPEC §3, Eq. 8).
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/rolling_shutter.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The non-zero columns of H_i: those of [r_WC, q_WC] and those of y_i.
template <typename S>
struct FeatureJacobian {
  Mat<S, 2, 7> J_h_pose;  ///< d(u, v)/d[r_WC, q_WC]
  Mat<S, 2, 6> J_h_yi;    ///< d(u, v)/d y_i
};

/// h_C = R_CW (rho (a - r_WC) + m(theta, phi)) — Eq. 8 multiplied by rho,
/// which leaves the projection unchanged and stays finite as rho -> 0.
/// pose = [r_WC, q_WC] (7 values), y = y_i. Jacobians when not null.
template <typename S>
Vec3<S> directionInCamera(const Mat<S, 7, 1>& pose, const Vec6<S>& y, Mat<S, 3, 7>* J_hC_pose,
                          Mat<S, 3, 6>* J_hC_yi);

/// h_i = project(h_C), with H_i's non-zero blocks when J is not null.
/// kBehindCamera when h_C.z <= 0; other statuses from CameraModel::project.
template <typename S>
Status predictFeaturePixel(const CameraModel<S>& camera, const Mat<S, 7, 1>& pose,
                           const Vec6<S>& y, Vec2<S>& h, FeatureJacobian<S>* J);

/// Projections from a row's pose in the rolling-shutter prediction below
/// (after the global-shutter one that starts it).
constexpr int kRowTimeIterations = 4;
static_assert(kRowTimeIterations >= 2, "a fixed-point step, then at least one secant step");

/// h_i under a rolling shutter (beyond the SPEC, whose §3 is a global
/// shutter; docs/engine.md): y_i projected from the pose at the time its own
/// row is exposed, poseAtRow(pose, motion, v). The row depends on the
/// projection: v solves v_seen(v) = v, started from the global-shutter row
/// by one fixed-point step, then secant steps, with 1 + kRowTimeIterations
/// projections in all, the last with J (bounded work); under 1e-4 px of a
/// search over rows at 140 deg/s and a 30 ms readout (test_rolling_shutter).
/// J is at that row time held fixed. Two approximations, both measured only
/// through the TUM results: the row's own dependence on the state is left
/// out (it scales d v / d x by 1 / (1 - s), s = d v_seen / d v, about 0.06 at
/// 1.9 rad/s of pitch), and so are the columns of v_W and omega_C, which move
/// h_i by v tau and omega tau (a pixel or two at the top and bottom rows, not
/// in S_i either): the velocities are taken as known over one readout.
/// d q_tau / d q chains into the q columns. A global shutter (readout_s = 0)
/// is exactly predictFeaturePixel.
template <typename S>
Status predictFeaturePixel(const CameraModel<S>& camera, const Mat<S, 7, 1>& pose,
                           const CameraMotion<S>& motion, const Vec6<S>& y, Vec2<S>& h,
                           FeatureJacobian<S>* J);

}  // namespace didslam
