// Camera prediction f_v and its Jacobians F_v, G_v (Eq. 5, 7).
#include <didslam/motion_model.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>

namespace didslam {

template <typename S>
CameraState<S> predictCameraState(const CameraState<S>& xv, S dt, Mat<S, 13, 13>* F,
                                  Mat<S, 13, 6>* G) {
  using L = StateLayout;
  const Vec3<S> r = xv.template segment<3>(L::kR);
  const Quat<S> q = xv.template segment<4>(L::kQ);
  const Vec3<S> v = xv.template segment<3>(L::kV);
  const Vec3<S> w = xv.template segment<3>(L::kW);

  // Eq. 5 with V = Omega = 0 (their mean): r' = r + v dt, q' = q ⊗ q(w dt).
  Mat<S, 4, 3> J_dq_u;
  const Quat<S> dq = quatFromRotationVector<S>(w * dt, &J_dq_u);
  CameraState<S> out;
  out.template segment<3>(L::kR) = r + v * dt;
  out.template segment<4>(L::kQ) = quatMultiply(q, dq);
  out.template segment<3>(L::kV) = v;
  out.template segment<3>(L::kW) = w;

  // dq'/dw = Left(q) dq(u)/du du/dw, u = w dt; V and Omega enter exactly as
  // v dt and w dt do, so G shares these blocks.
  const Mat<S, 4, 3> J_q_w = quatLeft(q).lazyProduct(J_dq_u) * dt;
  if (F) {
    F->setIdentity();
    F->template block<3, 3>(L::kR, L::kV) = Mat3<S>::Identity() * dt;
    F->template block<4, 4>(L::kQ, L::kQ) = quatRight(dq);
    F->template block<4, 3>(L::kQ, L::kW) = J_q_w;
  }
  if (G) {
    G->setZero();
    G->template block<3, 3>(L::kR, 0) = Mat3<S>::Identity() * dt;
    G->template block<4, 3>(L::kQ, 3) = J_q_w;
    G->template block<3, 3>(L::kV, 0).setIdentity();
    G->template block<3, 3>(L::kW, 3).setIdentity();
  }
  return out;
}

template <typename S>
Mat6<S> impulseCovariance(const MotionNoise<S>& noise, S dt) {
  Mat6<S> Q = Mat6<S>::Zero();
  const S qa = noise.sigma_a * noise.sigma_a * dt * dt;
  const S qw = noise.sigma_alpha * noise.sigma_alpha * dt * dt;
  for (int i = 0; i < 3; ++i) {
    Q(i, i) = qa;
    Q(3 + i, 3 + i) = qw;
  }
  return Q;
}

#define DIDSLAM_INSTANTIATE(S)                                                           \
  template CameraState<S> predictCameraState<S>(const CameraState<S>&, S, Mat<S, 13, 13>*, \
                                                Mat<S, 13, 6>*);                         \
  template Mat6<S> impulseCovariance<S>(const MotionNoise<S>&, S);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
