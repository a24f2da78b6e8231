// Eq. 8 in the rho-scaled form, with its analytic Jacobians.
#include <didslam/inverse_depth.hpp>
#include <didslam/measurement_model.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>

#include <cmath>

namespace didslam {

template <typename S>
Vec3<S> directionInCamera(const Mat<S, 7, 1>& pose, const Vec6<S>& y, Mat<S, 3, 7>* J_pose,
                          Mat<S, 3, 6>* J_y) {
  using L = StateLayout;
  const Vec3<S> r = pose.template segment<3>(L::kR);
  const Quat<S> q = pose.template segment<4>(L::kQ);
  const Vec3<S> a = y.template segment<3>(L::kAnchor);
  const S rho = y(L::kRho);
  Vec3<S> dm_dtheta, dm_dphi;
  const Vec3<S> m = rayDirection(y(L::kTheta), y(L::kPhi), &dm_dtheta, &dm_dphi);
  const Vec3<S> a_minus_r = a - r;
  const Vec3<S> k = rho * a_minus_r + m;  // the world-frame vector R_CW rotates
  const Mat3<S> R_CW = rotationMatrix(q).transpose();
  if (J_pose) {
    J_pose->template block<3, 3>(0, L::kR) = -rho * R_CW;
    J_pose->template block<3, 4>(0, L::kQ) = jacobianRotateInverse(q, k);
  }
  if (J_y) {
    J_y->template block<3, 3>(0, L::kAnchor) = rho * R_CW;
    J_y->col(L::kTheta) = R_CW.lazyProduct(dm_dtheta);
    J_y->col(L::kPhi) = R_CW.lazyProduct(dm_dphi);
    J_y->col(L::kRho) = R_CW.lazyProduct(a_minus_r);
  }
  return R_CW.lazyProduct(k);
}

template <typename S>
Status predictFeaturePixel(const CameraModel<S>& camera, const Mat<S, 7, 1>& pose,
                           const Vec6<S>& y, Vec2<S>& h, FeatureJacobian<S>* J) {
  Mat<S, 3, 7> J_hC_pose;
  Mat<S, 3, 6> J_hC_y;
  const Vec3<S> h_C =
      directionInCamera(pose, y, J ? &J_hC_pose : nullptr, J ? &J_hC_y : nullptr);
  Mat<S, 2, 3> J_uv_hC;
  const Status st = camera.project(h_C, h, J ? &J_uv_hC : nullptr);
  if (st != Status::kOk) return st;
  if (J) {
    J->J_h_pose = J_uv_hC.lazyProduct(J_hC_pose);
    J->J_h_yi = J_uv_hC.lazyProduct(J_hC_y);
  }
  return Status::kOk;
}

template <typename S>
Status predictFeaturePixel(const CameraModel<S>& camera, const Mat<S, 7, 1>& pose,
                           const CameraMotion<S>& motion, const Vec6<S>& y, Vec2<S>& h,
                           FeatureJacobian<S>* J) {
  const bool rolling = camera.intrinsics().readout_s != S(0);
  // Under a rolling shutter this projection only starts the row search: its
  // Jacobian would be overwritten.
  Status st = predictFeaturePixel(camera, pose, y, h, rolling ? nullptr : J);
  if (st != Status::kOk || !rolling) return st;
  Pose<S> at_stamp;
  at_stamp.r_WC = pose.template segment<3>(StateLayout::kR);
  at_stamp.q_WC = pose.template segment<4>(StateLayout::kQ);
  // Solve g(v) = v_seen(pose at row v) - v = 0 for the row v: the first
  // step from the global-shutter row is a fixed-point step, the later ones
  // secant steps (g is nearly linear in v over a readout).
  Mat4<S> J_qtau_q;
  auto seenFrom = [&](S row, FeatureJacobian<S>* Jr, Vec2<S>& out) {
    const Pose<S> at_row = poseAtRow(camera.intrinsics(), at_stamp, motion, row, &J_qtau_q);
    Mat<S, 7, 1> row_pose;
    row_pose << at_row.r_WC, at_row.q_WC;
    return predictFeaturePixel(camera, row_pose, y, out, Jr);
  };
  S v_prev = h(1);
  st = seenFrom(v_prev, nullptr, h);
  if (st != Status::kOk) return st;
  S g_prev = h(1) - v_prev;
  S v = h(1);
  for (int it = 1; it < kRowTimeIterations; ++it) {
    const bool last = it + 1 == kRowTimeIterations;
    st = seenFrom(v, last ? J : nullptr, h);
    if (st != Status::kOk) return st;
    if (last) break;
    const S g = h(1) - v;
    const S slope = g - g_prev;
    const S v_next = slope != S(0) ? v - g * (v - v_prev) / slope : h(1);
    v_prev = v;
    g_prev = g;
    v = std::isfinite(v_next) ? v_next : h(1);
  }
  if (J) {
    const Mat<S, 2, 4> J_h_qtau = J->J_h_pose.template rightCols<4>();
    J->J_h_pose.template rightCols<4>() = J_h_qtau.lazyProduct(J_qtau_q);
  }
  return Status::kOk;
}

#define DIDSLAM_INSTANTIATE(S)                                                              \
  template Vec3<S> directionInCamera<S>(const Mat<S, 7, 1>&, const Vec6<S>&, Mat<S, 3, 7>*, \
                                        Mat<S, 3, 6>*);                                     \
  template Status predictFeaturePixel<S>(const CameraModel<S>&, const Mat<S, 7, 1>&,        \
                                         const Vec6<S>&, Vec2<S>&, FeatureJacobian<S>*); \
  template Status predictFeaturePixel<S>(const CameraModel<S>&, const Mat<S, 7, 1>&,        \
                                         const CameraMotion<S>&, const Vec6<S>&, Vec2<S>&,  \
                                         FeatureJacobian<S>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
