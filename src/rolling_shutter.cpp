// The row's exposure time and the pose at it (rolling_shutter.hpp).
#include <didslam/rolling_shutter.hpp>
#include <didslam/rotation.hpp>

#include <cmath>

namespace didslam {

template <typename S>
S rowTime(const CameraIntrinsics<S>& k, S v) {
  if (k.readout_s == S(0) || k.height < 2) return S(0);
  // A row off the image is read at the nearer edge's time: the rows read are
  // the image's, and a far-off prediction then cannot swing the pose.
  const S row = std::fmin(std::fmax(v, S(0)), S(k.height - 1));
  return k.readout_s * (row / S(k.height - 1) - S(0.5));
}

template <typename S>
Pose<S> poseAtTime(const Pose<S>& pose, const CameraMotion<S>& motion, S tau, Mat4<S>* J_q) {
  const Quat<S> dq = quatFromRotationVector<S>(motion.w_C * tau, nullptr);
  Pose<S> out;
  out.r_WC = pose.r_WC + motion.v_W * tau;
  out.q_WC = quatMultiply(pose.q_WC, dq);
  if (J_q) *J_q = quatRight(dq);
  return out;
}

#define DIDSLAM_INSTANTIATE(S)                                                     \
  template S rowTime<S>(const CameraIntrinsics<S>&, S);                            \
  template Pose<S> poseAtTime<S>(const Pose<S>&, const CameraMotion<S>&, S, Mat4<S>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
