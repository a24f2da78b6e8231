// Pinhole + radial–tangential projection, its Jacobian, and its bounded inverse.
#include <didslam/camera_model.hpp>

#include <cmath>
#include <limits>

namespace didslam {

namespace {

// d/dr [r (1 + k1 r² + k2 r⁴ + k3 r⁶)] as a polynomial in s = r².
template <typename S>
S radialSlope(const CameraIntrinsics<S>& k, S s) {
  return S(1) + s * (S(3) * k.k1 + s * (S(5) * k.k2 + s * S(7) * k.k3));
}

// The first r in (0, kFoldSearchRadius] where the radial slope reaches 0:
// a scan over s = r² in 6 400 steps of s_max / 6 400 (1/64 in s: the slope
// is a cubic in s, so only a pair of roots closer than that could be
// missed), then bisection to the float's precision. kFoldSearchRadius itself
// when the slope stays positive: a polynomial that still folds past 84°
// (a small negative k3) would put such points near the centre, and no image
// of this model sees that far.
template <typename S>
S foldRadiusOf(const CameraIntrinsics<S>& k) {
  const S s_max = S(CameraModel<S>::kFoldSearchRadius * CameraModel<S>::kFoldSearchRadius);
  constexpr int kSteps = 6400;
  S lo = S(0);
  for (int i = 1; i <= kSteps; ++i) {
    const S hi = s_max * S(i) / S(kSteps);
    if (radialSlope(k, hi) > S(0)) {
      lo = hi;
      continue;
    }
    S a = lo, b = hi;  // slope(a) > 0 >= slope(b)
    for (int it = 0; it < 40; ++it) {
      const S m = S(0.5) * (a + b);
      (radialSlope(k, m) > S(0) ? a : b) = m;
    }
    return std::sqrt(a);
  }
  return std::sqrt(s_max);
}

}  // namespace

template <typename S>
Status CameraModel<S>::init(const CameraIntrinsics<S>& k) {
  const S params[] = {k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3, k.readout_s};
  for (S p : params)
    if (!std::isfinite(p)) return Status::kNonFinite;
  if (k.width <= 0 || k.height <= 0 || !(k.fx > S(0)) || !(k.fy > S(0)))
    return Status::kInvalidArgument;
  // A readout longer than a second is no video camera's.
  if (!(k.readout_s >= S(0)) || k.readout_s > S(1)) return Status::kInvalidArgument;
  k_ = k;
  fold_radius_ = foldRadiusOf(k);
  fold_radius2_ = fold_radius_ * fold_radius_;
  valid_ = true;
  return Status::kOk;
}

template <typename S>
Vec2<S> CameraModel<S>::distort(const Vec2<S>& xn, Mat2<S>* J) const {
  const S x = xn(0), y = xn(1);
  const S r2 = x * x + y * y;
  const S radial = S(1) + r2 * (k_.k1 + r2 * (k_.k2 + r2 * k_.k3));
  const S dradial_dr2 = k_.k1 + r2 * (S(2) * k_.k2 + S(3) * r2 * k_.k3);
  Vec2<S> xd;
  xd(0) = x * radial + S(2) * k_.p1 * x * y + k_.p2 * (r2 + S(2) * x * x);
  xd(1) = y * radial + k_.p1 * (r2 + S(2) * y * y) + S(2) * k_.p2 * x * y;
  if (J) {
    const S cross = S(2) * x * y * dradial_dr2 + S(2) * k_.p1 * x + S(2) * k_.p2 * y;
    (*J)(0, 0) = radial + S(2) * x * x * dradial_dr2 + S(2) * k_.p1 * y + S(6) * k_.p2 * x;
    (*J)(0, 1) = cross;
    (*J)(1, 0) = cross;
    (*J)(1, 1) = radial + S(2) * y * y * dradial_dr2 + S(6) * k_.p1 * y + S(2) * k_.p2 * x;
  }
  return xd;
}

template <typename S>
Status CameraModel<S>::project(const Vec3<S>& p_C, Vec2<S>& uv, Mat<S, 2, 3>* J) const {
  if (!valid_) return Status::kInvalidArgument;
  if (!p_C.allFinite()) return Status::kNonFinite;
  if (!(p_C(2) > S(0))) return Status::kBehindCamera;
  const S inv_z = S(1) / p_C(2);
  const Vec2<S> xn(p_C(0) * inv_z, p_C(1) * inv_z);
  // Past the fold the polynomial is not the lens: no pixel sees the point.
  if (!(xn.squaredNorm() < fold_radius2_)) return Status::kOutsideImage;
  Mat2<S> J_xd_xn;
  const Vec2<S> xd = distort(xn, J ? &J_xd_xn : nullptr);
  const Vec2<S> out(k_.fx * xd(0) + k_.cx, k_.fy * xd(1) + k_.cy);
  if (!out.allFinite()) return Status::kNonFinite;
  uv = out;
  if (J) {
    Mat<S, 2, 3> J_xn_p;
    J_xn_p << inv_z, S(0), -xn(0) * inv_z,
              S(0), inv_z, -xn(1) * inv_z;
    Mat2<S> F = Mat2<S>::Zero();
    F(0, 0) = k_.fx;
    F(1, 1) = k_.fy;
    *J = F.lazyProduct(J_xd_xn).lazyProduct(J_xn_p);
  }
  return Status::kOk;
}

template <typename S>
Status CameraModel<S>::unproject(const Vec2<S>& uv, Vec2<S>& xn_out, Mat2<S>* J) const {
  if (!valid_) return Status::kInvalidArgument;
  if (!uv.allFinite()) return Status::kNonFinite;
  const Vec2<S> xd((uv(0) - k_.cx) / k_.fx, (uv(1) - k_.cy) / k_.fy);
  const S tol_px = sizeof(S) == 4 ? S(1e-3) : S(1e-6);
  const S f = k_.fx > k_.fy ? k_.fx : k_.fy;
  Vec2<S> xn = xd;  // the distortion is near identity at the centre
  Mat2<S> Jd;
  for (int it = 0; it <= kMaxUndistortIterations; ++it) {
    const Vec2<S> r = distort(xn, &Jd) - xd;
    const S det = Jd(0, 0) * Jd(1, 1) - Jd(0, 1) * Jd(1, 0);
    if (!(det > S(0)) || !std::isfinite(det)) return Status::kNotConverged;  // folded over
    if (r.norm() * f <= tol_px) {
      xn_out = xn;
      if (J) {
        // x_n = d^-1(x_d(u, v)): the inverse of the distortion Jacobian,
        // scaled by the pixel-to-x_d derivative diag(1/f_x, 1/f_y).
        Mat2<S> inv;
        inv << Jd(1, 1), -Jd(0, 1), -Jd(1, 0), Jd(0, 0);
        inv /= det;
        inv.col(0) /= k_.fx;
        inv.col(1) /= k_.fy;
        *J = inv;
      }
      return Status::kOk;
    }
    if (it == kMaxUndistortIterations) break;
    // Newton step on d(x_n) - x_d = 0 (2x2 solve by Cramer's rule).
    const Vec2<S> step((Jd(1, 1) * r(0) - Jd(0, 1) * r(1)) / det,
                       (-Jd(1, 0) * r(0) + Jd(0, 0) * r(1)) / det);
    xn -= step;
    if (!xn.allFinite()) return Status::kNotConverged;
  }
  return Status::kNotConverged;
}

template <typename S>
bool CameraModel<S>::inImage(const Vec2<S>& uv, S margin_px) const {
  return uv(0) >= margin_px && uv(1) >= margin_px &&
         uv(0) <= S(k_.width - 1) - margin_px && uv(1) <= S(k_.height - 1) - margin_px;
}

template class CameraModel<float>;
template class CameraModel<double>;

}  // namespace didslam
