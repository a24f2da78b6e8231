// Inverse-depth features (SPEC §1, Eq. 3–4).
//
// y = [x, y, z, theta, phi, rho]: anchor a = (x, y, z) in W, the ray
// m(theta, phi) = [cos(phi) sin(theta), -sin(phi), cos(phi) cos(theta)], and
// the point p = a + m / rho.
#pragma once

#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// m(theta, phi), a unit vector; with its partial derivatives when asked.
template <typename S>
Vec3<S> rayDirection(S theta, S phi, Vec3<S>* dm_dtheta, Vec3<S>* dm_dphi);

/// theta = atan2(d_x, d_z), phi = atan2(-d_y, sqrt(d_x² + d_z²)) of a world
/// direction d, with the 2x3 Jacobian d(theta, phi)/dd. kDegenerate when d is
/// zero or lies along ±y (theta undefined there); kNonFinite for NaN input.
template <typename S>
Status rayAngles(const Vec3<S>& d, S& theta, S& phi, Mat<S, 2, 3>* J_angles_d);

/// p = a + m / rho with dp/dy (3x6). kDegenerate when |rho| is too small for
/// the point to be finite (a point at infinity has no Euclidean form).
template <typename S>
Status inverseDepthToEuclidean(const Vec6<S>& y, Vec3<S>& p, Mat<S, 3, 6>* J_p_y);

/// The inverse-depth coding of point p anchored at a, with dy/dp and dy/da
/// (6x3 each). kDegenerate when p coincides with a or lies straight above or
/// below it.
template <typename S>
Status euclideanToInverseDepth(const Vec3<S>& anchor, const Vec3<S>& p, Vec6<S>& y,
                               Mat<S, 6, 3>* J_y_p, Mat<S, 6, 3>* J_y_a);

}  // namespace didslam
