// DI-D: parallax, the sine-rule inverse depth, and its Jacobians by the chain
// rule through rays, angles and the baseline.
#include <didslam/delayed_init.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>

#include <cmath>

namespace didslam {

namespace {

/// The angle between a and c, and its gradients. Written as
/// acos(â·ĉ): d/da = -(ĉ - (â·ĉ) â) / (|a| sin), likewise for c.
template <typename S>
bool angleBetween(const Vec3<S>& a, const Vec3<S>& c, S& angle, Vec3<S>* d_da, Vec3<S>* d_dc) {
  const S na = a.norm(), nc = c.norm();
  if (!(na > S(0)) || !(nc > S(0))) return false;
  const Vec3<S> ah = a / na, ch = c / nc;
  const Vec3<S> cr(ah(1) * ch(2) - ah(2) * ch(1), ah(2) * ch(0) - ah(0) * ch(2),
                   ah(0) * ch(1) - ah(1) * ch(0));
  const S s = cr.norm();
  const S co = ah.dot(ch);
  angle = std::atan2(s, co);  // well conditioned at every angle
  const S kMinSin = sizeof(S) == 4 ? S(1e-4) : S(1e-9);
  if (s < kMinSin) return false;  // parallel: the gradient is undefined
  if (d_da) *d_da = -(ch - co * ah) / (na * s);
  if (d_dc) *d_dc = -(ah - co * ch) / (nc * s);
  return true;
}

/// Ray through uv in the camera frame, [x_n, y_n, 1], with d/d(uv).
template <typename S>
Status cameraRay(const CameraModel<S>& camera, const Vec2<S>& uv, Vec3<S>& ray, Mat<S, 3, 2>* J) {
  Vec2<S> xn;
  Mat2<S> J_xn_uv;
  const Status st = camera.unproject(uv, xn, J ? &J_xn_uv : nullptr);
  if (st != Status::kOk) return st;
  ray = Vec3<S>(xn(0), xn(1), S(1));
  if (J) {
    J->template topRows<2>() = J_xn_uv;
    J->row(2).setZero();
  }
  return Status::kOk;
}

}  // namespace

template <typename S>
Status worldRay(const CameraModel<S>& camera, const Pose<S>& pose, const Vec2<S>& uv, Vec3<S>& d) {
  Vec3<S> ray;
  const Status st = cameraRay<S>(camera, uv, ray, nullptr);
  if (st != Status::kOk) return st;
  d = rotationMatrix(pose.q_WC).lazyProduct(ray);
  d.normalize();
  return Status::kOk;
}

template <typename S>
Status computeParallax(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                       const Pose<S>& pose2, const Vec2<S>& uv2, Parallax<S>& out) {
  Vec3<S> d1, d2;
  Status st = worldRay(camera, pose1, uv1, d1);
  if (st != Status::kOk) return st;
  st = worldRay(camera, pose2, uv2, d2);
  if (st != Status::kOk) return st;
  const Vec3<S> b = pose2.r_WC - pose1.r_WC;
  Parallax<S> p;
  p.baseline_m = b.norm();
  if (!(p.baseline_m > S(0))) return Status::kDegenerate;
  if (!angleBetween<S>(d1, b, p.beta, nullptr, nullptr)) return Status::kDegenerate;
  if (!angleBetween<S>(d2, Vec3<S>(-b), p.gamma, nullptr, nullptr)) return Status::kDegenerate;
  p.alpha = S(3.14159265358979323846) - p.beta - p.gamma;
  out = p;
  return Status::kOk;
}

template <typename S>
Status promoteCandidate(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                        const Pose<S>& pose2, const Vec2<S>& uv2, Promotion<S>& out) {
  if (!pose1.r_WC.allFinite() || !pose1.q_WC.allFinite() || !pose2.r_WC.allFinite() ||
      !pose2.q_WC.allFinite() || !uv1.allFinite() || !uv2.allFinite())
    return Status::kNonFinite;
  // Rays in W (not normalised: angles and theta/phi do not need it, and the
  // Jacobians stay simple): d = R(q) [x_n, y_n, 1].
  Vec3<S> ray1, ray2;
  Mat<S, 3, 2> J_ray1_uv1, J_ray2_uv2;
  Status st = cameraRay<S>(camera, uv1, ray1, &J_ray1_uv1);
  if (st != Status::kOk) return st;
  st = cameraRay<S>(camera, uv2, ray2, &J_ray2_uv2);
  if (st != Status::kOk) return st;
  const Mat3<S> R1 = rotationMatrix(pose1.q_WC), R2 = rotationMatrix(pose2.q_WC);
  const Vec3<S> d1 = R1.lazyProduct(ray1), d2 = R2.lazyProduct(ray2);
  const Mat<S, 3, 4> J_d1_q1 = jacobianRotate(pose1.q_WC, ray1);
  const Mat<S, 3, 4> J_d2_q2 = jacobianRotate(pose2.q_WC, ray2);
  const Mat<S, 3, 2> J_d1_uv1 = R1.lazyProduct(J_ray1_uv1);
  const Mat<S, 3, 2> J_d2_uv2 = R2.lazyProduct(J_ray2_uv2);

  const Vec3<S> b = pose2.r_WC - pose1.r_WC;
  const S nb = b.norm();
  if (!(nb > S(0))) return Status::kDegenerate;
  Promotion<S> p;
  Vec3<S> dbeta_dd1, dbeta_db, dgamma_dd2, dgamma_dnb;
  if (!angleBetween<S>(d1, b, p.parallax.beta, &dbeta_dd1, &dbeta_db)) return Status::kDegenerate;
  if (!angleBetween<S>(d2, Vec3<S>(-b), p.parallax.gamma, &dgamma_dd2, &dgamma_dnb))
    return Status::kDegenerate;
  const Vec3<S> dgamma_db = -dgamma_dnb;
  const S beta = p.parallax.beta, gamma = p.parallax.gamma;
  p.parallax.alpha = S(3.14159265358979323846) - beta - gamma;
  p.parallax.baseline_m = nb;
  const S sg = std::sin(gamma);
  const S sa = std::sin(beta + gamma);  // sin(alpha)
  const S kMinSin = sizeof(S) == 4 ? S(1e-4) : S(1e-9);
  if (!(sg > kMinSin) || !(sa > kMinSin)) return Status::kDegenerate;

  // rho = sin(alpha) / (|b| sin(gamma)) with alpha = pi - beta - gamma.
  const S rho = sa / (nb * sg);
  const S drho_dbeta = std::cos(beta + gamma) / (nb * sg);
  const S drho_dgamma = -std::sin(beta) / (nb * sg * sg);
  const S drho_dnb = -rho / nb;
  // d rho / d b through beta, gamma and |b|.
  const Vec3<S> drho_db =
      drho_dbeta * dbeta_db + drho_dgamma * dgamma_db + drho_dnb * (b / nb);

  S theta, phi;
  Mat<S, 2, 3> J_ang_d1;
  st = rayAngles<S>(d1, theta, phi, &J_ang_d1);
  if (st != Status::kOk) return st;

  p.y << pose1.r_WC(0), pose1.r_WC(1), pose1.r_WC(2), theta, phi, rho;
  // Current camera: rho depends on r_WC through b and on q_WC through d2.
  p.J_y_xv.setZero();
  p.J_y_xv.template block<1, 3>(5, 0) = drho_db.transpose();
  p.J_y_xv.template block<1, 4>(5, 3) = drho_dgamma * dgamma_dd2.transpose().lazyProduct(J_d2_q2);
  // Candidate inputs [r1, q1, uv1, uv2].
  p.J_y_lambda.setZero();
  p.J_y_lambda.template block<3, 3>(0, 0).setIdentity();
  p.J_y_lambda.template block<2, 4>(3, 3) = J_ang_d1.lazyProduct(J_d1_q1);
  p.J_y_lambda.template block<2, 2>(3, 7) = J_ang_d1.lazyProduct(J_d1_uv1);
  p.J_y_lambda.template block<1, 3>(5, 0) = -drho_db.transpose();
  p.J_y_lambda.template block<1, 4>(5, 3) = drho_dbeta * dbeta_dd1.transpose().lazyProduct(J_d1_q1);
  p.J_y_lambda.template block<1, 2>(5, 7) = drho_dbeta * dbeta_dd1.transpose().lazyProduct(J_d1_uv1);
  p.J_y_lambda.template block<1, 2>(5, 9) = drho_dgamma * dgamma_dd2.transpose().lazyProduct(J_d2_uv2);
  if (!p.y.allFinite() || !p.J_y_xv.allFinite() || !p.J_y_lambda.allFinite())
    return Status::kNonFinite;
  out = p;
  return Status::kOk;
}

template <typename S>
Status promoteOnRay(const CameraModel<S>& camera, const Pose<S>& pose1, const Vec2<S>& uv1,
                    S rho_prior, Promotion<S>& out) {
  if (!pose1.r_WC.allFinite() || !pose1.q_WC.allFinite() || !uv1.allFinite() ||
      !std::isfinite(rho_prior))
    return Status::kNonFinite;
  Vec3<S> ray1;
  Mat<S, 3, 2> J_ray1_uv1;
  Status st = cameraRay<S>(camera, uv1, ray1, &J_ray1_uv1);
  if (st != Status::kOk) return st;
  const Mat3<S> R1 = rotationMatrix(pose1.q_WC);
  const Vec3<S> d1 = R1.lazyProduct(ray1);
  S theta, phi;
  Mat<S, 2, 3> J_ang_d1;
  st = rayAngles<S>(d1, theta, phi, &J_ang_d1);
  if (st != Status::kOk) return st;
  Promotion<S> p;
  p.y << pose1.r_WC(0), pose1.r_WC(1), pose1.r_WC(2), theta, phi, rho_prior;
  p.J_y_lambda.template block<3, 3>(0, 0).setIdentity();
  p.J_y_lambda.template block<2, 4>(3, 3) =
      J_ang_d1.lazyProduct(jacobianRotate(pose1.q_WC, ray1));
  p.J_y_lambda.template block<2, 2>(3, 7) = J_ang_d1.lazyProduct(R1.lazyProduct(J_ray1_uv1));
  if (!p.y.allFinite() || !p.J_y_lambda.allFinite()) return Status::kNonFinite;
  out = p;
  return Status::kOk;
}

template <typename S>
Status trackResidual(const CameraModel<S>& camera, const Vec6<S>& y, const Vec3<S>& c_mid,
                     const Vec3<S>& d_mid, S& px) {
  if (!camera.valid()) return Status::kInvalidArgument;
  if (!y.allFinite() || !c_mid.allFinite() || !d_mid.allFinite()) return Status::kNonFinite;
  // h_W = rho (r1 - c_mid) + m(theta, phi): the direction from c_mid to the
  // point, scaled by rho (Eq. 9 before the rotation into the camera).
  const Vec3<S> m = rayDirection<S>(y(StateLayout::kTheta), y(StateLayout::kPhi), nullptr, nullptr);
  const Vec3<S> h_W = y(StateLayout::kRho) * (y.template head<3>() - c_mid) + m;
  const Vec3<S> cr(h_W(1) * d_mid(2) - h_W(2) * d_mid(1), h_W(2) * d_mid(0) - h_W(0) * d_mid(2),
                   h_W(0) * d_mid(1) - h_W(1) * d_mid(0));
  const S along = h_W.dot(d_mid), across = cr.norm();
  if (!(along > S(0))) return Status::kBehindCamera;
  px = camera.intrinsics().fx * std::atan2(across, along);
  return std::isfinite(px) ? Status::kOk : Status::kNonFinite;
}

template <typename S>
Mat<S, 6, 13> poseCloneJacobian(const Pose<S>& pose) {
  // d(2 vec(q ⊗ q̂*))/dq = 2 [0 I] Right(q̂*).
  Mat<S, 6, 13> J = Mat<S, 6, 13>::Zero();
  J.template block<3, 3>(0, StateLayout::kR).setIdentity();
  const Quat<S> q_conj(pose.q_WC(0), -pose.q_WC(1), -pose.q_WC(2), -pose.q_WC(3));
  J.template block<3, 4>(3, StateLayout::kQ) = S(2) * quatRight<S>(q_conj).template bottomRows<3>();
  return J;
}

template <typename S>
Pose<S> clonedPose(const Pose<S>& pose, const Vec6<S>& clone, Mat<S, 4, 3>* J_q_dtheta) {
  // d(exp(δθ) ⊗ q)/dδθ = Right(q) d exp(δθ)/dδθ.
  Mat<S, 4, 3> J_exp;
  const Quat<S> dq = quatFromRotationVector<S>(Vec3<S>(clone(3), clone(4), clone(5)), &J_exp);
  Pose<S> out;
  out.r_WC = pose.r_WC + Vec3<S>(clone(0), clone(1), clone(2));
  out.q_WC = quatMultiply<S>(dq, pose.q_WC);
  if (J_q_dtheta) *J_q_dtheta = quatRight<S>(pose.q_WC).lazyProduct(J_exp);
  return out;
}

template <typename S>
Mat6<S> promotionCloneJacobian(const Promotion<S>& pr, const Mat<S, 4, 3>& J_q1_dtheta) {
  Mat6<S> J;
  J.template leftCols<3>() = pr.J_y_lambda.template leftCols<3>();
  J.template rightCols<3>() = pr.J_y_lambda.template block<6, 4>(0, 3).lazyProduct(J_q1_dtheta);
  return J;
}

template <typename S>
S measuredInverseDepthVariance(const Mat<S, 7, 7>& P_pose, const Promotion<S>& pr,
                               const Mat6<S>& P_extra) {
  constexpr int kRho = StateLayout::kRho;
  const Mat<S, 1, 7> J = pr.J_y_xv.template block<1, 7>(kRho, 0);
  return J.lazyProduct(P_pose).lazyProduct(J.transpose())(0, 0) + P_extra(kRho, kRho);
}

template <typename S>
S fuseInverseDepthPrior(const Mat<S, 7, 7>& P_pose, S rho_prior, S sigma_prior, Promotion<S>& pr,
                        Mat6<S>& P_extra) {
  return fuseInverseDepthPrior<S>(measuredInverseDepthVariance<S>(P_pose, pr, P_extra), rho_prior,
                                  sigma_prior, pr, P_extra);
}

template <typename S>
S fuseInverseDepthPrior(S var_measured, S rho_prior, S sigma_prior, Promotion<S>& pr,
                        Mat6<S>& P_extra) {
  constexpr int kRho = StateLayout::kRho;
  const S var_prior = sigma_prior * sigma_prior;
  const S w = var_prior / (var_measured + var_prior);
  // rho = w rho_D + (1 - w) rho_prior: the rho row and column of every
  // input's contribution scale by w, the prior adds its own share.
  pr.y(kRho) = w * pr.y(kRho) + (S(1) - w) * rho_prior;
  pr.J_y_xv.row(kRho) *= w;
  pr.J_y_lambda.row(kRho) *= w;
  P_extra.row(kRho) *= w;
  P_extra.col(kRho) *= w;
  P_extra(kRho, kRho) += (S(1) - w) * (S(1) - w) * var_prior;
  return w;
}

template <typename S>
Mat6<S> promotionInputCovariance(const Mat<S, 6, 11>& J, const Mat<S, 7, 7>& P_pose1, S sigma_px) {
  // blkdiag(P_pose1, R_uv, R_uv) is block-diagonal, so the product splits.
  const Mat<S, 6, 7> Jp = J.template leftCols<7>();
  const Mat<S, 6, 4> Jz = J.template rightCols<4>();
  Mat6<S> P = Jp.lazyProduct(P_pose1).lazyProduct(Jp.transpose()) +
              (sigma_px * sigma_px) * Jz.lazyProduct(Jz.transpose());
  return (P + P.transpose()) * S(0.5);
}

#define DIDSLAM_INSTANTIATE(S)                                                                  \
  template Status worldRay<S>(const CameraModel<S>&, const Pose<S>&, const Vec2<S>&, Vec3<S>&); \
  template Status computeParallax<S>(const CameraModel<S>&, const Pose<S>&, const Vec2<S>&,     \
                                     const Pose<S>&, const Vec2<S>&, Parallax<S>&);             \
  template Status promoteCandidate<S>(const CameraModel<S>&, const Pose<S>&, const Vec2<S>&,    \
                                      const Pose<S>&, const Vec2<S>&, Promotion<S>&);           \
  template Mat6<S> promotionInputCovariance<S>(const Mat<S, 6, 11>&, const Mat<S, 7, 7>&, S);  \
  template Status promoteOnRay<S>(const CameraModel<S>&, const Pose<S>&, const Vec2<S>&, S,     \
                                  Promotion<S>&);                                               \
  template Status trackResidual<S>(const CameraModel<S>&, const Vec6<S>&, const Vec3<S>&,       \
                                   const Vec3<S>&, S&);                                         \
  template S measuredInverseDepthVariance<S>(const Mat<S, 7, 7>&, const Promotion<S>&,          \
                                             const Mat6<S>&);                                   \
  template S fuseInverseDepthPrior<S>(const Mat<S, 7, 7>&, S, S, Promotion<S>&, Mat6<S>&);     \
  template S fuseInverseDepthPrior<S>(S, S, S, Promotion<S>&, Mat6<S>&);                       \
  template Mat<S, 6, 13> poseCloneJacobian<S>(const Pose<S>&);                                  \
  template Pose<S> clonedPose<S>(const Pose<S>&, const Vec6<S>&, Mat<S, 4, 3>*);               \
  template Mat6<S> promotionCloneJacobian<S>(const Promotion<S>&, const Mat<S, 4, 3>&);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
