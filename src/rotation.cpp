// Quaternion algebra and the Jacobians of rotating a vector.
#include <didslam/rotation.hpp>

#include <cmath>

namespace didslam {

template <typename S>
Mat3<S> rotationMatrix(const Quat<S>& q) {
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  Mat3<S> R;
  R << S(1) - S(2) * (y * y + z * z), S(2) * (x * y - w * z), S(2) * (x * z + w * y),
       S(2) * (x * y + w * z), S(1) - S(2) * (x * x + z * z), S(2) * (y * z - w * x),
       S(2) * (x * z - w * y), S(2) * (y * z + w * x), S(1) - S(2) * (x * x + y * y);
  return R;
}

template <typename S>
Mat4<S> quatLeft(const Quat<S>& q) {
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  Mat4<S> L;
  L << w, -x, -y, -z,
       x,  w, -z,  y,
       y,  z,  w, -x,
       z, -y,  x,  w;
  return L;
}

template <typename S>
Mat4<S> quatRight(const Quat<S>& p) {
  const S w = p(0), x = p(1), y = p(2), z = p(3);
  Mat4<S> R;
  R << w, -x, -y, -z,
       x,  w,  z, -y,
       y, -z,  w,  x,
       z,  y, -x,  w;
  return R;
}

template <typename S>
Quat<S> quatMultiply(const Quat<S>& a, const Quat<S>& b) {
  return quatLeft(a).lazyProduct(b);
}

template <typename S>
Quat<S> quatFromRotationVector(const Vec3<S>& u, Mat<S, 4, 3>* J_q_u) {
  // q = [cos(t/2), s(t) u] with t = |u| and s(t) = sin(t/2)/t. The closed
  // form of s'(t)/t cancels badly for small t, so below the threshold the
  // series s = 1/2 - t²/48 + t⁴/3840 - t⁶/645120 and
  // s'(t)/t = -1/24 + t²/960 - t⁴/107520 are used; their truncation error
  // at the threshold is below the scalar's rounding.
  const S t2 = u.squaredNorm();
  const S t = std::sqrt(t2);
  const S kSeries = sizeof(S) == 4 ? S(0.1) : S(1e-2);
  S c, s, ds_over_t;
  if (t < kSeries) {
    const S t4 = t2 * t2;
    c = S(1) - t2 / S(8) + t4 / S(384) - t4 * t2 / S(46080);
    s = S(0.5) - t2 / S(48) + t4 / S(3840) - t4 * t2 / S(645120);
    ds_over_t = S(-1) / S(24) + t2 / S(960) - t4 / S(107520);
  } else {
    const S half = t / S(2);
    c = std::cos(half);
    s = std::sin(half) / t;
    ds_over_t = (std::cos(half) * half - std::sin(half)) / (t2 * t);
  }
  Quat<S> q;
  q << c, s * u(0), s * u(1), s * u(2);
  if (J_q_u) {
    // d cos(t/2)/du = -sin(t/2)/2 * u^T/t = -(s/2) u^T
    J_q_u->row(0) = -(s / S(2)) * u.transpose();
    // d(s u)/du = s I + u (s'(t)/t) u^T
    J_q_u->template bottomRows<3>() =
        s * Mat3<S>::Identity() + ds_over_t * u.lazyProduct(u.transpose());
  }
  return q;
}

template <typename S>
Vec3<S> rotationVectorFromQuat(const Quat<S>& q) {
  Vec3<S> v = q.template tail<3>();
  S w = q(0);
  if (w < S(0)) {  // the same rotation with angle in [0, pi]
    w = -w;
    v = -v;
  }
  const S n = v.norm();
  if (n < S(1e-12)) return S(2) * v / (w > S(0) ? w : S(1));
  const S angle = S(2) * std::atan2(n, w);
  return (angle / n) * v;
}

template <typename S>
Mat<S, 3, 4> jacobianRotate(const Quat<S>& q, const Vec3<S>& v) {
  // R(q) v = v + 2w (u × v) + 2 u × (u × v), u = (x, y, z), and
  // u × (u × v) = u (u·v) - v (u·u).
  const S w = q(0);
  const Vec3<S> u = q.template tail<3>();
  Mat3<S> skew_v, skew_u;  // [v]× and [u]×: a × b = [a]× b
  skew_v << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  skew_u << S(0), -u(2), u(1), u(2), S(0), -u(0), -u(1), u(0), S(0);
  Mat<S, 3, 4> J;
  J.col(0) = S(2) * skew_u.lazyProduct(v);  // 2 (u × v)
  J.template rightCols<3>() =
      S(-2) * w * skew_v +
      S(2) * (u.lazyProduct(v.transpose()) + u.dot(v) * Mat3<S>::Identity() -
              S(2) * v.lazyProduct(u.transpose()));
  return J;
}

template <typename S>
Mat<S, 3, 4> jacobianRotateInverse(const Quat<S>& q, const Vec3<S>& v) {
  // R(q)^T = R(q*) with q* = (w, -x, -y, -z): chain through the conjugate.
  Quat<S> qc;
  qc << q(0), -q(1), -q(2), -q(3);
  Mat<S, 3, 4> J = jacobianRotate(qc, v);
  J.template rightCols<3>() = -J.template rightCols<3>();
  return J;
}

template <typename S>
Quat<S> normalisedQuat(const Quat<S>& q, Mat4<S>* J) {
  const S n = q.norm();
  const Quat<S> qn = q / n;
  if (J) *J = (Mat4<S>::Identity() - qn.lazyProduct(qn.transpose())) / n;
  return qn;
}

#define DIDSLAM_INSTANTIATE(S)                                                          \
  template Mat3<S> rotationMatrix<S>(const Quat<S>&);                                   \
  template Quat<S> quatMultiply<S>(const Quat<S>&, const Quat<S>&);                     \
  template Mat4<S> quatLeft<S>(const Quat<S>&);                                         \
  template Mat4<S> quatRight<S>(const Quat<S>&);                                        \
  template Quat<S> quatFromRotationVector<S>(const Vec3<S>&, Mat<S, 4, 3>*);            \
  template Vec3<S> rotationVectorFromQuat<S>(const Quat<S>&);                           \
  template Mat<S, 3, 4> jacobianRotate<S>(const Quat<S>&, const Vec3<S>&);              \
  template Mat<S, 3, 4> jacobianRotateInverse<S>(const Quat<S>&, const Vec3<S>&);       \
  template Quat<S> normalisedQuat<S>(const Quat<S>&, Mat4<S>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
