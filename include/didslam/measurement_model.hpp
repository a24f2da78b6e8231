// Measurement model of an inverse-depth feature (SPEC §3, Eq. 8).
#pragma once

#include <didslam/camera_model.hpp>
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

}  // namespace didslam
