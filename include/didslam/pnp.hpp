// PnP: the camera pose from >= 4 reference points — the metric start
// (SPEC §9, Algorithm 2 of the paper).
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Bounds on the number of reference points. The scratch of solvePnP lives
/// on its stack and grows with kPnPMaxPoints: at 64, in double, no frame of
/// the solver exceeds ~5.5 KiB (-fstack-usage, GCC 12 -O3), and the deepest
/// chain (solvePnP -> epnpPose -> its 12x12 SVD) is ~12 KiB.
inline constexpr int kPnPMinPoints = 4;
inline constexpr int kPnPMaxPoints = 64;

/// Tuning of solvePnP. Invariant for a valid call: max_rms_px > 0,
/// max_iterations >= 1, 0 <= planar_ratio < 1 (all finite).
template <typename S>
struct PnPParams {
  /// Reprojection RMS (distorted pixels) above which the refined pose is
  /// refused with kNotConverged: the points do not fit one pose.
  S max_rms_px = S(2);
  /// Levenberg–Marquardt iterations of each refinement (each iteration is one
  /// evaluation of the cost and its Jacobian); the refinement runs from each
  /// of at most 4 initial poses.
  int max_iterations = 20;
  /// The set is planar for the initial pose when its RMS thickness normal to
  /// the best-fit plane is below planar_ratio times its RMS extent along its
  /// main axis; the refinement always uses the full 3-D points.
  S planar_ratio = S(1e-2);
};

/// What solvePnP found. T_WC: p_W = R(q_WC) p_C + r_WC (metres), q_WC unit.
template <typename S>
struct PnPResult {
  Pose<S> T_WC;
  S rms_px = S(0);      ///< sqrt(mean over points of |uv_hat - uv|^2), distorted pixels
  int iterations = 0;   ///< LM iterations of the refinement that gave T_WC (<= max_iterations)
  bool planar = false;  ///< the initial pose came from a homography (planar set)
};

/// The camera pose T_WC from n reference points (X_W, distorted uv) seen by
/// `camera`: undistortion, an initial pose (homography for a planar set,
/// EPnP otherwise), then Levenberg–Marquardt on the distorted-pixel
/// reprojection error with an analytic Jacobian. Deterministic; allocates
/// nothing.
///
/// Returns
/// - kOk: *out holds the pose, every point is in front of the camera and the
///   reprojection RMS is at most params.max_rms_px.
/// - kInvalidArgument: null points/out, n outside [kPnPMinPoints,
///   kPnPMaxPoints], an invalid camera or params.
/// - kNonFinite: a NaN/Inf in a reference point.
/// - kOutsideImage: a reference pixel outside the image, or where the
///   camera's distortion cannot be inverted (outside the calibrated model).
/// - kDegenerate: coincident or collinear world points, a homography or pose
///   the points do not determine (e.g. 3 of 4 planar points collinear), or a
///   solution that puts the points behind the camera.
/// - kNotConverged: the refined pose reprojects with RMS above
///   params.max_rms_px (*out then holds that pose and its RMS, so the caller
///   can report it).
/// On any other status *out is unchanged.
template <typename S>
Status solvePnP(const CameraModel<S>& camera, const ReferencePoint<S>* points, int n,
                const PnPParams<S>& params, PnPResult<S>* out);

extern template Status solvePnP<float>(const CameraModel<float>&, const ReferencePoint<float>*,
                                       int, const PnPParams<float>&, PnPResult<float>*);
extern template Status solvePnP<double>(const CameraModel<double>&,
                                        const ReferencePoint<double>*, int,
                                        const PnPParams<double>&, PnPResult<double>*);

}  // namespace didslam
