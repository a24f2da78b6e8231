// The rolling shutter (beyond the SPEC, whose §3 camera has a global shutter;
// docs/engine.md): when a row of the image is exposed, and where the camera is
// then under the constant-velocity motion of SPEC §2.
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The camera's velocities, v_W and omega_C of the state (SPEC §1).
template <typename S>
struct CameraMotion {
  Vec3<S> v_W = Vec3<S>::Zero();  ///< m/s, world frame
  Vec3<S> w_C = Vec3<S>::Zero();  ///< rad/s, camera frame
};

/// Seconds from the frame's time stamp to the exposure of row v:
/// tau = readout_s (v / (height - 1) - 1/2). The time stamp is taken as the
/// middle row's, so a global shutter (readout_s = 0) gives 0 everywhere. A
/// v outside the image counts as the nearer edge row (a NaN as row 0).
template <typename S>
S rowTime(const CameraIntrinsics<S>& k, S v);

/// The pose at time tau after `pose`: Eq. 5 over tau with no impulse,
/// r + v_W tau and q ⊗ q(omega_C tau). J_q = d q_tau / d q = Right(q(omega_C
/// tau)) when not null (the position's derivative is the identity).
template <typename S>
Pose<S> poseAtTime(const Pose<S>& pose, const CameraMotion<S>& motion, S tau, Mat4<S>* J_q);

/// poseAtTime at rowTime(k, v): the pose from which row v was seen.
template <typename S>
Pose<S> poseAtRow(const CameraIntrinsics<S>& k, const Pose<S>& pose, const CameraMotion<S>& motion,
                  S v, Mat4<S>* J_q) {
  return poseAtTime(pose, motion, rowTime(k, v), J_q);
}

}  // namespace didslam
