// Refinement of the PnP pose: Levenberg–Marquardt on the distorted-pixel
// reprojection error, with the analytic Jacobian of a left perturbation of
// the world-to-camera pose (Hartley & Zisserman Appendix 6; the on-manifold
// update of Sola, Deray, Atchuthan, "A micro Lie theory", 2018, Eq. 25).
//
// Why the distorted pixels and not the undistorted normalised coordinates
// the initial poses use: the pixel noise is isotropic in the distorted image,
// so least squares there is the maximum-likelihood pose; undistortion would
// stretch the noise towards the borders (k1 < 0).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include <didslam/rotation.hpp>

#include "pnp/pnp_detail.hpp"

namespace didslam::pnp {

template <typename S>
Status reprojectPoint(const CameraModel<S>& camera, const Mat3<S>& R_CW, const Vec3<S>& t_C,
                      const Vec3<S>& X_W, Vec2<S>* uv, Mat<S, 2, 6>* J_uv_delta) {
  const Vec3<S> p_C = R_CW.lazyProduct(X_W) + t_C;
  Mat<S, 2, 3> J_uv_pC;
  const Status s = camera.project(p_C, *uv, J_uv_delta ? &J_uv_pC : nullptr);
  if (s != Status::kOk) return s;
  if (J_uv_delta) {
    // p_C(delta) = exp([dtheta]x) p_C + dt  =>  dp_C/d(dtheta) = -[p_C]x,
    // dp_C/d(dt) = I (first order of exp([dtheta]x) = I + [dtheta]x).
    Mat3<S> minus_skew;
    minus_skew << S(0), p_C(2), -p_C(1), -p_C(2), S(0), p_C(0), p_C(1), -p_C(0), S(0);
    J_uv_delta->template leftCols<3>() = J_uv_pC.lazyProduct(minus_skew);
    J_uv_delta->template rightCols<3>() = J_uv_pC;
  }
  return Status::kOk;
}

template <typename S>
PoseCW<S> perturbPose(const PoseCW<S>& pose, const Vec6<S>& delta) {
  const Quat<S> dq = quatFromRotationVector<S>(delta.template head<3>(), nullptr);
  PoseCW<S> out;
  // Renormalised so that rounding does not accumulate over iterations.
  out.q_CW = normalisedQuat<S>(quatMultiply(dq, pose.q_CW), nullptr);
  out.t_C = rotationMatrix(dq).lazyProduct(pose.t_C) + delta.template tail<3>();
  return out;
}

template <typename S>
Quat<S> quatFromRotationMatrix(const Mat3<S>& R) {
  const Eigen::Quaternion<S> q(R);  // Shepperd's method, fixed size
  Quat<S> out(q.w(), q.x(), q.y(), q.z());
  out.normalize();
  return out(0) < S(0) ? Quat<S>(-out) : out;
}

namespace {

template <typename S>
struct NormalEquations {
  S cost = S(0);          // sum of squared pixel residuals
  S mean_depth = S(0);    // metres, scales dt in the step test and conditioning
  Mat6<S> H = Mat6<S>::Zero();  // J^T J
  Vec6<S> g = Vec6<S>::Zero();  // J^T r
};

// False when a point cannot be projected (behind the camera, non-finite):
// such a pose cannot explain pixels that were seen.
template <typename S>
bool evaluate(const CameraModel<S>& camera, const ReferencePoint<S>* points, int n,
              const PoseCW<S>& pose, NormalEquations<S>* ne) {
  const Mat3<S> R_CW = rotationMatrix(pose.q_CW);
  NormalEquations<S> out;
  for (int j = 0; j < n; ++j) {
    Vec2<S> uv;
    Mat<S, 2, 6> J;
    if (reprojectPoint(camera, R_CW, pose.t_C, points[j].X_W, &uv, &J) != Status::kOk)
      return false;
    const Vec2<S> r = uv - points[j].uv;
    out.cost += r.squaredNorm();
    out.H.noalias() += J.transpose().lazyProduct(J);
    out.g.noalias() += J.transpose().lazyProduct(r);
    out.mean_depth += (R_CW.row(2).dot(points[j].X_W) + pose.t_C(2));
  }
  out.mean_depth /= S(n);
  if (!std::isfinite(out.cost)) return false;
  *ne = out;
  return true;
}

// Eigenvalues of a symmetric 6x6 matrix by cyclic Jacobi rotations (Golub &
// Van Loan, "Matrix Computations", 4th ed., Algorithm 8.5.3). Eigen's
// SelfAdjointEigenSolver above 3x3 references the heap (a malloc fallback in
// its Householder tridiagonalisation); this is 6x6 on the stack, converges
// quadratically, and its sweep bound is never reached in practice.
template <typename S>
Vec6<S> symmetricEigenvalues(Mat6<S> A) {
  constexpr int kMaxSweeps = 30;
  const S tol = std::numeric_limits<S>::epsilon() * A.norm();
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    S off = S(0);
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) off += A(p, q) * A(p, q);
    if (std::sqrt(off) <= tol) break;
    for (int p = 0; p < 6; ++p) {
      for (int q = p + 1; q < 6; ++q) {
        if (A(p, q) == S(0)) continue;
        // The rotation that zeroes A(p, q) (Algorithm 8.5.1, symSchur2).
        const S tau = (A(q, q) - A(p, p)) / (S(2) * A(p, q));
        const S t = (tau >= S(0) ? S(1) : S(-1)) / (std::fabs(tau) + std::sqrt(S(1) + tau * tau));
        const S c = S(1) / std::sqrt(S(1) + t * t), s = t * c;
        for (int k = 0; k < 6; ++k) {  // A <- A J
          const S akp = A(k, p), akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < 6; ++k) {  // A <- J^T A
          const S apk = A(p, k), aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
      }
    }
  }
  return A.diagonal();
}

}  // namespace

template <typename S>
Status refinePose(const CameraModel<S>& camera, const ReferencePoint<S>* points, int n,
                  int max_iterations, PoseCW<S>* pose, S* rms_px, int* iterations) {
  constexpr S kEps = std::numeric_limits<S>::epsilon();
  // A step below this (radians, and metres per metre of depth) changes no
  // pixel by more than ~1e-7 f (double) / ~1e-4 f (float): the iteration has
  // reached the scalar's resolution.
  const S kStepTol = sizeof(S) == 4 ? S(1e-5) : S(1e-10);
  // Marquardt's damping (H + lambda diag(H)), started small since the initial
  // poses are close, raised tenfold on a rejected step; beyond kLambdaMax
  // no descent is left that rounding can resolve.
  const S kLambdaMax = S(1e8);
  S lambda = S(1e-4);

  PoseCW<S> cur = *pose;
  NormalEquations<S> ne;
  if (!evaluate(camera, points, n, cur, &ne)) return Status::kDegenerate;
  int it = 0;
  while (it < max_iterations) {
    ++it;
    Mat6<S> A = ne.H;
    A.diagonal() += lambda * ne.H.diagonal();
    const Eigen::LLT<Mat6<S>> llt(A);
    if (llt.info() != Eigen::Success) {
      lambda *= S(10);
      if (lambda > kLambdaMax) break;
      continue;
    }
    const Vec6<S> delta = llt.solve(-ne.g);
    if (!delta.allFinite()) return Status::kDegenerate;
    const S step = delta.template head<3>().norm() +
                   delta.template tail<3>().norm() / std::fabs(ne.mean_depth);
    if (step <= kStepTol) break;  // converged
    NormalEquations<S> trial;
    const PoseCW<S> cand = perturbPose(cur, delta);
    if (evaluate(camera, points, n, cand, &trial) && trial.cost <= ne.cost) {
      cur = cand;
      ne = trial;
      lambda = lambda * S(0.1) > S(1e-9) ? lambda * S(0.1) : S(1e-9);
    } else {
      lambda *= S(10);
      if (lambda > kLambdaMax) break;
    }
  }

  // The points fix the pose only when J^T J is regular. Rotation columns are
  // in px/rad, translation columns in px/m: scaled by the mean depth both are
  // ~f, so the eigenvalue ratio measures geometry, not units. Below 10 eps
  // the pose would be known to no digit of the scalar along some direction.
  Mat6<S> D = Mat6<S>::Identity();
  D.diagonal().template tail<3>().setConstant(std::fabs(ne.mean_depth));
  const Mat6<S> Hs = D.lazyProduct(ne.H).lazyProduct(D);
  const Vec6<S> eig = symmetricEigenvalues(Hs);
  const S lmin = eig.minCoeff(), lmax = eig.maxCoeff();
  if (!(lmax > S(0)) || !(lmin > S(10) * kEps * lmax)) return Status::kDegenerate;

  *pose = cur;
  *rms_px = std::sqrt(ne.cost / S(n));
  *iterations = it;
  return Status::kOk;
}

#define DIDSLAM_PNP_REFINEMENT(S)                                                            \
  template Status reprojectPoint<S>(const CameraModel<S>&, const Mat3<S>&, const Vec3<S>&,   \
                                    const Vec3<S>&, Vec2<S>*, Mat<S, 2, 6>*);                \
  template PoseCW<S> perturbPose<S>(const PoseCW<S>&, const Vec6<S>&);                       \
  template Quat<S> quatFromRotationMatrix<S>(const Mat3<S>&);                                \
  template Status refinePose<S>(const CameraModel<S>&, const ReferencePoint<S>*, int, int,   \
                                PoseCW<S>*, S*, int*);
DIDSLAM_PNP_REFINEMENT(float)
DIDSLAM_PNP_REFINEMENT(double)
#undef DIDSLAM_PNP_REFINEMENT

}  // namespace didslam::pnp
