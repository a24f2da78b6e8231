// The steps of solvePnP, private to the core: the point set's principal
// axes, the two initial poses (homography, EPnP), and the refinement on the
// distorted-pixel reprojection error.
#pragma once

#include <Eigen/Geometry>

#include <didslam/camera_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam::pnp {

/// The pose the solver iterates on, world to camera: p_C = R(q_CW) X_W + t_C
/// (t_C = -R_CW r_WC, metres). q_CW unit.
template <typename S>
struct PoseCW {
  Quat<S> q_CW = Quat<S>(S(1), S(0), S(0), S(0));
  Vec3<S> t_C = Vec3<S>::Zero();
};

/// Centroid and principal axes of the world points: axes columns e1, e2, e3
/// (right-handed, e3 = e1 x e2) with variances[k] the variance along e_k,
/// variances[0] >= variances[1] >= variances[2] >= 0.
template <typename S>
struct PrincipalAxes {
  Vec3<S> centroid = Vec3<S>::Zero();
  Mat3<S> axes = Mat3<S>::Identity();
  Vec3<S> variances = Vec3<S>::Zero();
};

/// Initial poses to refine: the refinement runs from each and keeps the one
/// of least cost, since a start can lie in the basin of a wrong minimum
/// (the planar two-fold ambiguity; a poor EPnP linearisation at n = 4).
inline constexpr int kMaxStarts = 4;
template <typename S>
struct Starts {
  PoseCW<S> pose[kMaxStarts];
  int count = 0;
  void add(const PoseCW<S>& p) {
    if (count < kMaxStarts) pose[count++] = p;
  }
};

template <typename S>
PrincipalAxes<S> principalAxes(const ReferencePoint<S>* points, int n);

/// Planar starts: the homography from plane coordinates (along e1, e2) to the
/// undistorted normalised coordinates xn by normalised DLT, decomposed into
/// a pose, and that pose with the plane flipped about the line of sight (the
/// other minimum of the planar problem). kDegenerate when the DLT's null
/// space is not one-dimensional.
template <typename S>
Status homographyPose(const ReferencePoint<S>* points, const Vec2<S>* xn, int n,
                      const PrincipalAxes<S>& axes, Starts<S>* starts);

/// Non-planar starts: the EPnP candidates (n >= 4) that put every point in
/// front of the camera. When there is none: kDegenerate if a candidate puts
/// every point behind the camera, kNotConverged if they all mix signs.
/// Either way the caller adds other starts.
template <typename S>
Status epnpPose(const ReferencePoint<S>* points, const Vec2<S>* xn, int n,
                const PrincipalAxes<S>& axes, Starts<S>* starts);

/// uv = pi(p_C) with p_C = R_CW X_W + t_C, and, when J_uv_delta is not null,
/// its derivative with respect to the perturbation delta = (dtheta, dt) of
/// perturbPose: d uv/d delta = J_uv_pC [-[p_C]x, I3]. The camera's status
/// (kBehindCamera, kNonFinite) when the point cannot be projected.
template <typename S>
Status reprojectPoint(const CameraModel<S>& camera, const Mat3<S>& R_CW, const Vec3<S>& t_C,
                      const Vec3<S>& X_W, Vec2<S>* uv, Mat<S, 2, 6>* J_uv_delta);

/// The pose moved by delta = (dtheta, dt), a left perturbation in the camera
/// frame: p_C <- exp([dtheta]x) p_C + dt, i.e. q_CW <- q(dtheta) ⊗ q_CW,
/// t_C <- R(q(dtheta)) t_C + dt.
template <typename S>
PoseCW<S> perturbPose(const PoseCW<S>& pose, const Vec6<S>& delta);

/// Levenberg–Marquardt on the distorted-pixel reprojection error from
/// *pose, at most max_iterations iterations. On kOk *pose is the refined
/// pose, *rms_px its RMS and *iterations the iterations used. kDegenerate
/// when a point is behind the camera at the start, or the normal matrix at
/// the end is singular to the scalar's precision (the points do not fix the
/// pose).
template <typename S>
Status refinePose(const CameraModel<S>& camera, const ReferencePoint<S>* points, int n,
                  int max_iterations, PoseCW<S>* pose, S* rms_px, int* iterations);

/// det(A) of a 3x3 matrix as the triple product (no LU needed).
template <typename S>
S det3(const Mat3<S>& A) {
  return A.col(0).dot(A.col(1).cross(A.col(2)));
}

/// Unit quaternion of a rotation matrix (w >= 0).
template <typename S>
Quat<S> quatFromRotationMatrix(const Mat3<S>& R);

}  // namespace didslam::pnp
