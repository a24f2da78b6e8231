// Eq. 8 in the rho-scaled form, with its analytic Jacobians.
#include <didslam/inverse_depth.hpp>
#include <didslam/measurement_model.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>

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

#define DIDSLAM_INSTANTIATE(S)                                                              \
  template Vec3<S> directionInCamera<S>(const Mat<S, 7, 1>&, const Vec6<S>&, Mat<S, 3, 7>*, \
                                        Mat<S, 3, 6>*);                                     \
  template Status predictFeaturePixel<S>(const CameraModel<S>&, const Mat<S, 7, 1>&,        \
                                         const Vec6<S>&, Vec2<S>&, FeatureJacobian<S>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
