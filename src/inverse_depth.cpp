// Conversions between inverse-depth and Euclidean points, with Jacobians.
#include <didslam/inverse_depth.hpp>
#include <didslam/state_layout.hpp>

#include <cmath>

namespace didslam {

template <typename S>
Vec3<S> rayDirection(S theta, S phi, Vec3<S>* dm_dtheta, Vec3<S>* dm_dphi) {
  const S st = std::sin(theta), ct = std::cos(theta);
  const S sp = std::sin(phi), cp = std::cos(phi);
  if (dm_dtheta) *dm_dtheta = Vec3<S>(cp * ct, S(0), -cp * st);
  if (dm_dphi) *dm_dphi = Vec3<S>(-sp * st, -cp, -sp * ct);
  return Vec3<S>(cp * st, -sp, cp * ct);
}

template <typename S>
Status rayAngles(const Vec3<S>& d, S& theta, S& phi, Mat<S, 2, 3>* J) {
  if (!d.allFinite()) return Status::kNonFinite;
  const S h2 = d(0) * d(0) + d(2) * d(2);  // squared horizontal length s²
  const S n2 = h2 + d(1) * d(1);
  // theta is undefined on the y axis; refuse rays within ~1e-6 rad of it.
  if (!(n2 > S(0)) || h2 <= n2 * S(1e-12)) return Status::kDegenerate;
  const S h = std::sqrt(h2);
  theta = std::atan2(d(0), d(2));
  phi = std::atan2(-d(1), h);
  if (J) {
    // dtheta/dd = [d_z, 0, -d_x] / s²;
    // dphi/dd = [d_x d_y / (s n²), -s / n², d_z d_y / (s n²)].
    (*J)(0, 0) = d(2) / h2;
    (*J)(0, 1) = S(0);
    (*J)(0, 2) = -d(0) / h2;
    (*J)(1, 0) = d(0) * d(1) / (h * n2);
    (*J)(1, 1) = -h / n2;
    (*J)(1, 2) = d(2) * d(1) / (h * n2);
  }
  return Status::kOk;
}

template <typename S>
Status inverseDepthToEuclidean(const Vec6<S>& y, Vec3<S>& p, Mat<S, 3, 6>* J) {
  using L = StateLayout;
  if (!y.allFinite()) return Status::kNonFinite;
  const S rho = y(L::kRho);
  const S kMinRho = sizeof(S) == 4 ? S(1e-6) : S(1e-12);
  if (!(std::fabs(rho) > kMinRho)) return Status::kDegenerate;
  Vec3<S> dm_dt, dm_dp;
  const Vec3<S> m = rayDirection(y(L::kTheta), y(L::kPhi), &dm_dt, &dm_dp);
  const S inv_rho = S(1) / rho;
  p = y.template segment<3>(L::kAnchor) + m * inv_rho;
  if (J) {
    J->template block<3, 3>(0, L::kAnchor).setIdentity();
    J->col(L::kTheta) = dm_dt * inv_rho;
    J->col(L::kPhi) = dm_dp * inv_rho;
    J->col(L::kRho) = -m * (inv_rho * inv_rho);
  }
  return Status::kOk;
}

template <typename S>
Status euclideanToInverseDepth(const Vec3<S>& a, const Vec3<S>& p, Vec6<S>& y,
                               Mat<S, 6, 3>* J_y_p, Mat<S, 6, 3>* J_y_a) {
  using L = StateLayout;
  if (!a.allFinite() || !p.allFinite()) return Status::kNonFinite;
  const Vec3<S> d = p - a;
  S theta, phi;
  Mat<S, 2, 3> J_ang;
  const Status st = rayAngles(d, theta, phi, &J_ang);
  if (st != Status::kOk) return st;
  const S n = d.norm();
  Vec6<S> out;
  out.template segment<3>(L::kAnchor) = a;
  out(L::kTheta) = theta;
  out(L::kPhi) = phi;
  out(L::kRho) = S(1) / n;
  // dy/dd: zero for the anchor rows, J_ang for the angles, -d^T/n³ for rho.
  Mat<S, 6, 3> J_y_d = Mat<S, 6, 3>::Zero();
  J_y_d.template block<2, 3>(L::kTheta, 0) = J_ang;
  J_y_d.row(L::kRho) = -d.transpose() / (n * n * n);
  if (J_y_p) *J_y_p = J_y_d;
  if (J_y_a) {
    *J_y_a = -J_y_d;  // d = p - a
    J_y_a->template block<3, 3>(L::kAnchor, 0) += Mat3<S>::Identity();
  }
  y = out;
  return Status::kOk;
}

#define DIDSLAM_INSTANTIATE(S)                                                      \
  template Vec3<S> rayDirection<S>(S, S, Vec3<S>*, Vec3<S>*);                       \
  template Status rayAngles<S>(const Vec3<S>&, S&, S&, Mat<S, 2, 3>*);              \
  template Status inverseDepthToEuclidean<S>(const Vec6<S>&, Vec3<S>&, Mat<S, 3, 6>*); \
  template Status euclideanToInverseDepth<S>(const Vec3<S>&, const Vec3<S>&, Vec6<S>&, \
                                             Mat<S, 6, 3>*, Mat<S, 6, 3>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
