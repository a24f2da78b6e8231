// Delayed inverse-depth (DI-D) initialisation: parallax of a tracked
// candidate and its promotion to a state feature (SPEC §7, Fig. 3,
// Algorithm 7).
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/state_layout.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The triangle of a candidate λ: first seen at pixel uv1 from pose 1, now
/// at uv2 from pose 2. b = r_WC2 - r_WC1; beta = angle(d1, b),
/// gamma = angle(d2, -b), alpha = pi - beta - gamma (the angle at the point).
template <typename S>
struct Parallax {
  S alpha = S(0);       ///< rad, parallax angle at the point
  S beta = S(0);        ///< rad
  S gamma = S(0);       ///< rad
  S baseline_m = S(0);  ///< |b|
};

/// The promoted feature y_new = g(r1, q1, u1, v1, r_WC, q_WC, u2, v2) and its
/// Jacobians: J_y_xv (6x13) with respect to the current camera state (non-zero
/// in the r_WC, q_WC columns) and J_y_lambda (6x11) with respect to the
/// candidate's own inputs [r1 (3), q1 (4), u1 v1 (2), u2 v2 (2)].
template <typename S>
struct Promotion {
  Parallax<S> parallax;
  Vec6<S> y = Vec6<S>::Zero();
  Mat<S, 6, 13> J_y_xv = Mat<S, 6, 13>::Zero();
  Mat<S, 6, 11> J_y_lambda = Mat<S, 6, 11>::Zero();
};

/// Unit ray in W through distorted pixel uv seen from pose (SPEC §7: d = R(q) ray(u, v)).
/// kNotConverged / kNonFinite from the camera's unprojection.
template <typename S>
Status worldRay(const CameraModel<S>& camera, const Pose<S>& pose, const Vec2<S>& uv, Vec3<S>& d);

/// The parallax of a candidate. kDegenerate when the baseline is zero or a
/// ray is parallel to it.
template <typename S>
Status computeParallax(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                       const Pose<S>& pose2, const Vec2<S>& uv2, Parallax<S>& out);

/// y_new = [r1, theta(d1), phi(d1), rho] with rho = sin(alpha) / (|b| sin(gamma))
/// (the sine rule: the depth along d1 is |b| sin(gamma) / sin(alpha)), and its
/// Jacobians. pose2 is the current camera pose. kDegenerate for a degenerate
/// triangle (alpha, beta or gamma near 0 or pi) or a ray along ±y (theta
/// undefined).
template <typename S>
Status promoteCandidate(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                        const Pose<S>& pose2, const Vec2<S>& uv2, Promotion<S>& out);

/// A candidate that has not (yet) seen parallax enough for its depth to be
/// measured, promoted on its ray with an inverse-depth prior instead (SPEC
/// §7, beyond the paper; the undelayed start of Civera et al.):
/// y_new = [r1, theta(d1), phi(d1), rho_prior]. J_y_xv is zero (nothing of
/// the current camera enters), J_y_lambda holds the anchor and angle rows;
/// the prior's variance enters through fuseInverseDepthPrior. kNonFinite,
/// the camera's kNotConverged, kDegenerate for a ray along ±y.
template <typename S>
Status promoteOnRay(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                    S rho_prior, Promotion<S>& out);

/// The track's consistency with one static point (SPEC §7, beyond the
/// paper): the point y (a promotion's [r1, theta, phi, rho]) against the
/// ray d_mid (a unit vector in W) on which a third pose of the track, centred
/// at c_mid, saw it; px = f_x * angle(d_mid, y - c_mid), the angle in pixels
/// of the focal length (the lens's distortion left out: a test, not a
/// measurement). A track that slid along a look-alike edge or pattern looks
/// like parallax to two views; a third one tells the slide from depth. The
/// direction to the point is taken scaled by rho (h_W of Eq. 9), so a point
/// far away is fine. kBehindCamera when the point lies behind c_mid's view
/// of it (more than 90 degrees off the ray), kNonFinite for a NaN,
/// kInvalidArgument for an invalid camera.
template <typename S>
Status trackResidual(const CameraModel<S>& camera, const Vec6<S>& y, const Vec3<S>& c_mid,
                     const Vec3<S>& d_mid, S& px);

/// SPEC §7, beyond the paper: a stochastic clone of a pose, c = [δr, δθ]
/// (6 values in a map slot), holds its world-frame errors — the true pose is
/// r = r̂ + δr, q = exp(δθ) ⊗ q̂ — so the filter corrects a past pose
/// through the clone's correlations with the camera. At the clone's birth c
/// is zero and depends on the camera state through dc/dx_v (6x13): δr = r - r̂,
/// δθ = 2 vec(q ⊗ q̂*), taken at the current pose.
template <typename S>
Mat<S, 6, 13> poseCloneJacobian(const Pose<S>& pose);

/// A pose as its clone c corrects it (any pose the clone's errors apply to,
/// such as a candidate's pose at its own image row): [r + δr, exp(δθ) ⊗ q],
/// and d q / d δθ (4x3) when J_q_dtheta is not null.
template <typename S>
Pose<S> clonedPose(const Pose<S>& pose, const Vec6<S>& clone, Mat<S, 4, 3>* J_q_dtheta);

/// dy/dc (6x6) of a promotion whose pose 1 is clonedPose(pose1, c): the
/// pose 1 columns of J_y_lambda (r1, q1) chained through J_q1_dtheta.
template <typename S>
Mat6<S> promotionCloneJacobian(const Promotion<S>& pr, const Mat<S, 4, 3>& J_q1_dtheta);

/// sigma_D² = J_rho,pose P_pose J_rho,pose^T + P_extra(rho, rho): the
/// variance of the inverse depth the parallax measured, from the current
/// pose's covariance P_pose (7x7, [r_WC, q_WC]) through the rho row of
/// pr.J_y_xv, and from the candidate's inputs (P_extra,
/// promotionInputCovariance).
template <typename S>
S measuredInverseDepthVariance(const Mat<S, 7, 7>& P_pose, const Promotion<S>& pr,
                               const Mat6<S>& P_extra);

/// Fuses the promoted feature's inverse depth with an independent prior
/// rho ~ N(rho_prior, sigma_prior²) (SPEC §7: the depth from the parallax,
/// weighed by how well the parallax measured it): with sigma_D² =
/// J_rho,pose P_pose J_rho,pose^T + P_extra(rho, rho), the variance of the
/// measured rho, the fused rho = w rho_D + (1 − w) rho_prior with
/// w = sigma_prior² / (sigma_D² + sigma_prior²); the rho rows of the
/// Jacobians are scaled by w and P_extra(rho, rho) gains (1 − w)² sigma_prior².
/// A well-measured depth (sigma_D << sigma_prior) is left almost as it is; a
/// depth the parallax says nothing about becomes the prior. P_pose is the
/// 7x7 covariance of the current pose [r_WC, q_WC]. Returns w.
template <typename S>
S fuseInverseDepthPrior(const Mat<S, 7, 7>& P_pose, S rho_prior, S sigma_prior, Promotion<S>& pr,
                        Mat6<S>& P_extra);

/// The same with sigma_D² given: for a candidate whose pose 1 is a clone in
/// the state, sigma_D² comes from the joint covariance of the current pose
/// and the clone (CandidateStore).
template <typename S>
S fuseInverseDepthPrior(S var_measured, S rho_prior, S sigma_prior, Promotion<S>& pr,
                        Mat6<S>& P_extra);

/// P_extra = J_lambda blkdiag(P_pose1, R_uv, R_uv) J_lambda^T, the part of the
/// new feature's covariance that comes from the candidate's own inputs
/// (SPEC §7); the filter adds J_y_xv P_vv J_y_xv^T and the cross-covariance.
template <typename S>
Mat6<S> promotionInputCovariance(const Mat<S, 6, 11>& J_y_lambda, const Mat<S, 7, 7>& P_pose1,
                                 S sigma_px);

}  // namespace didslam
