// The metric start (SPEC §9, Algorithm 2): the initial camera covariance
// around the PnP pose, the one a reset keeps the pose under, and the
// reference points as features of known world position.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/engine_params.hpp>
#include <didslam/feature_map.hpp>
#include <didslam/filter.hpp>
#include <didslam/image.hpp>
#include <didslam/motion_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/state_layout.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// x_v = [r, q, 0, 0]: the camera at pose, at rest.
template <typename S>
CameraState<S> cameraStateAtRest(const Pose<S>& pose);

/// P0 of x_v = [r, q, 0, 0]: sigma_r0², sigma_v0², sigma_w0² on the
/// diagonal, and for q the image of a rotation-vector error of sigma_q0 per
/// axis through q ⊗ q(e), plus a tiny multiple of q q^T so that the 13x13
/// block is definite.
template <typename S>
CameraCovariance<S> initialCameraCovariance(const Pose<S>& pose, const EngineParams<S>& params);

/// The camera covariance after a reset (SPEC §8a): the pose keeps its 7x7
/// covariance P_pose, the velocities restart as at the start (sigma_v0,
/// sigma_w0, uncorrelated), and q regains the tiny q q^T term that
/// renormalisation took out of its block.
template <typename S>
CameraCovariance<S> resetCameraCovariance(const Quat<S>& q_WC, const Mat<S, 7, 7>& P_pose,
                                          const EngineParams<S>& params);

/// P0 of x_v = [r, q, 0, 0] at a pose solved from n points (SPEC §8a, a
/// relocalisation): the pose block is the inverse of the points' Fisher
/// information, sum over j of J_j^T (sigma_px² I + J_p S_j J_p^T)^-1 J_j,
/// where J_j is the distorted pixel's Jacobian in [r_WC, rotation vector in
/// C] and S_j = sigma_m[j]² I the point's own uncertainty, so the filter is
/// as unsure of the pose as the points' geometry says (a compact cluster
/// leaves translation and rotation nearly interchangeable) and can correct
/// it; the rotation block mapped to q as in initialCameraCovariance and at
/// least sigma_r0, sigma_q0 on the diagonal. kDegenerate when the points do
/// not determine the pose (information not definite), kOutsideImage when a
/// point does not project.
template <typename S>
Status solvedCameraCovariance(const CameraModel<S>& camera, const Pose<S>& pose,
                              const ReferencePoint<S>* points, const S* sigma_m, int n,
                              const EngineParams<S>& params, CameraCovariance<S>* P0);
/// A reference point as a feature (SPEC §9): anchored at the camera centre
/// r_WC, the ray to X_j, rho = 1/|X_j - r_WC|. y depends on the camera
/// through the anchor and d = X_j - r_WC (J_y_xv), and on X_j's own
/// uncertainty sigma_reference_m (in P_extra). kDegenerate (from
/// euclideanToInverseDepth) when X_j is at the camera centre or straight
/// above or below it.
template <typename S>
Status referenceFeature(const Vec3<S>& r_WC, const Vec3<S>& X_W, S sigma_reference_m,
                        Vec6<S>& y, Mat<S, 6, 13>& J_y_xv, Mat6<S>& P_extra);

/// Each of the n reference points a feature of the filter and the map
/// (referenceFeature from the filter's camera centre), its patch cut from
/// the first frame at its pixel. referenceFeature's statuses, Patch's
/// kOutsideImage, and FeatureMap::add's; on failure the points before the
/// failing one stay added.
template <typename Config>
Status addReferenceFeatures(Filter<Config>& filter, FeatureMap<Config>& map,
                            const ReferencePoint<typename Config::Scalar>* refs, int n,
                            const GreyImageView& first_image,
                            typename Config::Scalar sigma_reference_m);

/// Algorithm 2: the pose T_WC from the reference points in the first frame
/// (solvePnP), the filter restarted around it (cameraStateAtRest,
/// initialCameraCovariance) and each reference point a feature of the
/// emptied map (addReferenceFeatures); *T_WC receives the pose. PnP's
/// statuses (kDegenerate, kOutsideImage, kNotConverged, …), the filter's
/// and addReferenceFeatures'.
template <typename Config>
Status startMetric(const CameraModel<typename Config::Scalar>& camera,
                   const EngineParams<typename Config::Scalar>& params,
                   const ReferencePoint<typename Config::Scalar>* refs, int n,
                   const GreyImageView& first_image, Filter<Config>& filter,
                   FeatureMap<Config>& map, Pose<typename Config::Scalar>* T_WC);

}  // namespace didslam
