// Quaternions and rotations with their Jacobians (SPEC §1–2).
//
// q = (w, x, y, z), Hamilton, stored as a 4-vector in the state layout.
// R(q) is the rotation matrix of a unit q; every function here treats q as
// the polynomial it is (no implicit normalisation), so the Jacobians are
// exactly those of the functions as evaluated.
#pragma once

#include <didslam/types.hpp>

namespace didslam {

/// R(q) for a unit quaternion: p_W = R(q_WC) p_C.
template <typename S> Mat3<S> rotationMatrix(const Quat<S>& q);

/// Hamilton product a ⊗ b.
template <typename S> Quat<S> quatMultiply(const Quat<S>& a, const Quat<S>& b);

/// Matrix of left multiplication: q ⊗ p = quatLeft(q) p.
template <typename S> Mat4<S> quatLeft(const Quat<S>& q);

/// Matrix of right multiplication: q ⊗ p = quatRight(p) q.
template <typename S> Mat4<S> quatRight(const Quat<S>& p);

/// q(u) = [cos(|u|/2), sin(|u|/2) u/|u|] (Eq. 5), and its 4x3 Jacobian when
/// J_q_u is not null. The small-|u| limit uses a Taylor series, so u = 0 is
/// exact and smooth.
template <typename S> Quat<S> quatFromRotationVector(const Vec3<S>& u, Mat<S, 4, 3>* J_q_u);

/// The rotation vector of a unit quaternion (inverse of quatFromRotationVector
/// for angles in [0, pi]).
template <typename S> Vec3<S> rotationVectorFromQuat(const Quat<S>& q);

/// d(R(q) v)/dq, 3x4.
template <typename S> Mat<S, 3, 4> jacobianRotate(const Quat<S>& q, const Vec3<S>& v);

/// d(R(q)^T v)/dq, 3x4 — the world-to-camera rotation of the measurement model.
template <typename S> Mat<S, 3, 4> jacobianRotateInverse(const Quat<S>& q, const Vec3<S>& v);

/// q / |q| and, when J is not null, its Jacobian (I - q̂ q̂^T) / |q|.
/// Precondition: |q| > 0.
template <typename S> Quat<S> normalisedQuat(const Quat<S>& q, Mat4<S>* J);

}  // namespace didslam
