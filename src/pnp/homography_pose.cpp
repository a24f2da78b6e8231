// Planar start of the PnP: normalised DLT homography and its decomposition
// into a pose (Hartley & Zisserman, "Multiple View Geometry", 2nd ed.,
// Algorithm 4.2; Zhang, "A flexible new technique for camera calibration",
// PAMI 2000, §2.3 and Appendix C).
#include <Eigen/SVD>

#include <cmath>
#include <limits>

#include <didslam/rotation.hpp>

#include "pnp/pnp_detail.hpp"

namespace didslam::pnp {

template <typename S>
Status homographyPose(const ReferencePoint<S>* points, const Vec2<S>* xn, int n,
                      const PrincipalAxes<S>& ax, Starts<S>* starts) {
  const Vec3<S> e1 = ax.axes.col(0), e2 = ax.axes.col(1);
  // Plane coordinates P_j = (e1, e2)^T (X_j - c); their centroid is 0 by
  // construction. Hartley normalisation: both point sets scaled to a mean
  // distance sqrt(2) from their centroid, so the DLT's normal matrix is
  // conditioned independently of units and image position (H&Z §4.4.4).
  Vec2<S> mean_x = Vec2<S>::Zero();
  for (int j = 0; j < n; ++j) mean_x += xn[j];
  mean_x /= S(n);
  S dist_p = S(0), dist_x = S(0);
  for (int j = 0; j < n; ++j) {
    const Vec3<S> d = points[j].X_W - ax.centroid;
    dist_p += Vec2<S>(e1.dot(d), e2.dot(d)).norm();
    dist_x += (xn[j] - mean_x).norm();
  }
  if (!(dist_p > S(0)) || !(dist_x > S(0))) return Status::kDegenerate;
  const S kSqrt2 = std::sqrt(S(2));
  const S s_p = kSqrt2 * S(n) / dist_p;
  const S s_x = kSqrt2 * S(n) / dist_x;

  // x_j ~ H P_j gives two rows per point of A h = 0, h = H row-major
  // (H&Z Eq. 4.3): [0, -w x P^T, y P^T] and [w P^T, 0, -x P^T] with w = 1.
  // A^T A (9x9) is accumulated instead of A (2n x 9) to keep the scratch
  // fixed; normalisation keeps its squared condition number harmless.
  Mat<S, 9, 9> AtA = Mat<S, 9, 9>::Zero();
  for (int j = 0; j < n; ++j) {
    const Vec3<S> d = points[j].X_W - ax.centroid;
    const Vec3<S> P(s_p * e1.dot(d), s_p * e2.dot(d), S(1));
    const Vec2<S> x = s_x * (xn[j] - mean_x);
    Mat<S, 9, 1> a1 = Mat<S, 9, 1>::Zero(), a2 = Mat<S, 9, 1>::Zero();
    for (int k = 0; k < 3; ++k) {
      a1(3 + k) = -P(k);
      a1(6 + k) = x(1) * P(k);
      a2(k) = P(k);
      a2(6 + k) = -x(0) * P(k);
    }
    AtA.noalias() += a1.lazyProduct(a1.transpose());
    AtA.noalias() += a2.lazyProduct(a2.transpose());
  }
  // The eigen-decomposition of the symmetric A^T A by two-sided Jacobi SVD
  // (singular values = eigenvalues, descending; V = eigenvectors): Eigen's
  // SelfAdjointEigenSolver above 3x3 references the heap (its Householder
  // tridiagonalisation has a malloc fallback), fixed-size JacobiSVD does not.
  const Eigen::JacobiSVD<Mat<S, 9, 9>> svd_a(AtA, Eigen::ComputeFullV);
  const auto& lambda = svd_a.singularValues();
  // h is the eigenvector of the smallest eigenvalue. Its direction is only
  // defined when the second smallest is clearly non-zero: a two-dimensional
  // null space means the points do not fix H (e.g. three of four collinear).
  // eps of the largest eigenvalue is the rounding floor of A^T A; 10 eps
  // keeps a margin above it without refusing the legitimately small second
  // eigenvalue of 4 points in float (A^T A squares the condition number).
  const S kRankTol = S(10) * std::numeric_limits<S>::epsilon();
  if (!(lambda(7) > kRankTol * lambda(0))) return Status::kDegenerate;
  const Mat<S, 9, 1> h = svd_a.matrixV().col(8);
  Mat3<S> Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);

  // Undo the normalisation: H = T_x^-1 Hn T_p, T_p = diag(s_p, s_p, 1),
  // T_x^-1 = [1/s_x 0 m_x; 0 1/s_x m_y; 0 0 1].
  Mat3<S> Tx_inv;
  Tx_inv << S(1) / s_x, S(0), mean_x(0), S(0), S(1) / s_x, mean_x(1), S(0), S(0), S(1);
  Mat3<S> Tp = Mat3<S>::Identity();
  Tp(0, 0) = s_p;
  Tp(1, 1) = s_p;
  const Mat3<S> H = Tx_inv.lazyProduct(Hn).lazyProduct(Tp);

  // H = lambda [r1 r2 t'] with p_C = R' (P_x, P_y, 0) + t' (Zhang §2.3).
  // |r1| = |r2| = 1 fixes |lambda| (their mean, as noise makes them differ);
  // the sign makes the plane centroid (P = 0, depth t'_z) lie in front: every
  // depth on the plane is affine in P, so with all points in front their
  // centroid is too.
  const S norm_sum = H.col(0).norm() + H.col(1).norm();
  if (!(norm_sum > S(0))) return Status::kDegenerate;
  S scale = S(2) / norm_sum;
  if (H(2, 2) * scale < S(0)) scale = -scale;
  const Vec3<S> r1 = scale * H.col(0), r2 = scale * H.col(1);
  const Vec3<S> t_plane = scale * H.col(2);
  Mat3<S> M;
  M << r1, r2, r1.cross(r2);
  // Nearest rotation in the Frobenius norm (Zhang, Appendix C): U V^T, with
  // the last singular vector flipped if that would be a reflection.
  Eigen::JacobiSVD<Mat3<S>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3<S> U = svd.matrixU();
  const Mat3<S> V = svd.matrixV();
  if (det3<S>(U.lazyProduct(V.transpose())) < S(0)) U.col(2) = -U.col(2);
  const Mat3<S> R_plane = U.lazyProduct(V.transpose());

  // p_C = R' B^T (X_W - c) + t' with B = axes, so R_CW = R' B^T and
  // t_C = t' - R_CW c.
  if (!R_plane.allFinite() || !t_plane.allFinite()) return Status::kDegenerate;
  auto add = [&](const Mat3<S>& R_p) {
    PoseCW<S> pose;
    const Mat3<S> R_CW = R_p.lazyProduct(ax.axes.transpose());
    pose.q_CW = quatFromRotationMatrix(R_CW);
    pose.t_C = t_plane - R_CW.lazyProduct(ax.centroid);
    starts->add(pose);
  };
  add(R_plane);

  // The planar problem has (up to) two minima: under weak perspective the
  // image of a plane is unchanged when its normal n is reflected about the
  // line of sight v to its centroid, n' = 2 (n.v) v - n (Schweighofer & Pinz,
  // "Robust pose estimation from a planar target", PAMI 2006; Collins &
  // Bartoli, "Infinitesimal plane-based pose estimation", IJCV 2014, §5).
  // With few noisy points the homography can land in the wrong one, so the
  // flipped pose — the plane rotated about its centroid taking n to n' — is
  // a second start; the refinement keeps the better. Frontal views (n = v)
  // have one minimum and no second start.
  const Vec3<S> v = t_plane.normalized();
  const Vec3<S> n_C = R_plane.col(2);
  const Vec3<S> n_flip = S(2) * n_C.dot(v) * v - n_C;
  const Vec3<S> axis = n_C.cross(n_flip);
  const S sin_angle = axis.norm();
  if (sin_angle > S(1e-3)) {
    const S angle = std::atan2(sin_angle, n_C.dot(n_flip));
    const Mat3<S> R_flip =
        rotationMatrix<S>(quatFromRotationVector<S>((angle / sin_angle) * axis, nullptr));
    add(R_flip.lazyProduct(R_plane));
  }
  return Status::kOk;
}

template Status homographyPose<float>(const ReferencePoint<float>*, const Vec2<float>*, int,
                                      const PrincipalAxes<float>&, Starts<float>*);
template Status homographyPose<double>(const ReferencePoint<double>*, const Vec2<double>*, int,
                                       const PrincipalAxes<double>&, Starts<double>*);

}  // namespace didslam::pnp
