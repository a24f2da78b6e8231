// Non-planar start of the PnP: EPnP (Lepetit, Moreno-Noguer, Fua, "EPnP: An
// Accurate O(n) Solution to the PnP Problem", IJCV 81(2), 2009).
//
// Why EPnP and not the 6-point DLT: it needs only n >= 4 points (the DLT of
// the 3x4 projection matrix needs 6, and the metric start must accept 4-5
// non-planar points), it is O(n) with fixed 12x12 scratch whatever n is,
// and it gives the refinement a start close to the optimum. Its steps follow
// the paper's §3 and the authors' reference implementation (epnp.cpp):
// control points, barycentric coordinates, the null space of M, the three
// linearisations of the distance constraints (N = 4, 2, 3 basis vectors),
// Gauss–Newton on the betas, and the candidate of least reprojection error.
#include <Eigen/SVD>

#include <cmath>
#include <limits>

#include <didslam/pnp.hpp>

#include "pnp/pnp_detail.hpp"

namespace didslam::pnp {
namespace {

// The 6 pairs of the 4 control points, in the reference code's order.
constexpr int kPairA[6] = {0, 0, 0, 1, 1, 2};
constexpr int kPairB[6] = {1, 2, 3, 2, 3, 3};

template <typename S>
struct Epnp {
  const ReferencePoint<S>* points;
  const Vec2<S>* xn;
  int n;
  Vec3<S> cw[4];                         // control points in W
  Mat<S, 4, kPnPMaxPoints> alpha;        // barycentric coordinates, column j
  Mat<S, 12, 4> v;                       // null-space basis of M, smallest first
  Mat<S, 6, 10> L;                       // distance constraints (paper Eq. 13)
  Vec6<S> rho;                           // squared control-point distances in W
};

// L row k for the pair (a, b): |sum_i beta_i (v_i[a] - v_i[b])|^2 expanded
// in the 10 products B = [b11 b12 b22 b13 b23 b33 b14 b24 b34 b44].
template <typename S>
void computeL(Epnp<S>& e) {
  for (int k = 0; k < 6; ++k) {
    Vec3<S> dv[4];
    for (int i = 0; i < 4; ++i)
      dv[i] = e.v.col(i).template segment<3>(3 * kPairA[k]) -
              e.v.col(i).template segment<3>(3 * kPairB[k]);
    e.L(k, 0) = dv[0].dot(dv[0]);
    e.L(k, 1) = S(2) * dv[0].dot(dv[1]);
    e.L(k, 2) = dv[1].dot(dv[1]);
    e.L(k, 3) = S(2) * dv[0].dot(dv[2]);
    e.L(k, 4) = S(2) * dv[1].dot(dv[2]);
    e.L(k, 5) = dv[2].dot(dv[2]);
    e.L(k, 6) = S(2) * dv[0].dot(dv[3]);
    e.L(k, 7) = S(2) * dv[1].dot(dv[3]);
    e.L(k, 8) = S(2) * dv[2].dot(dv[3]);
    e.L(k, 9) = dv[3].dot(dv[3]);
    e.rho(k) = (e.cw[kPairA[k]] - e.cw[kPairB[k]]).squaredNorm();
  }
}

// min |A x - b| (A 6xK, K <= 5) by the normal equations and an unrolled
// Cholesky: Eigen's QR solve on these sizes goes through dynamic-size
// triangular blocks (a heap fallback and unbounded stack, refused by the
// link and stack proofs). The systems are tiny and, after EPnP's scaling
// of the control points, well conditioned enough for a start. NaN when the
// normal matrix is not positive definite.
template <typename S, int K>
Mat<S, K, 1> leastSquares(const Mat<S, 6, K>& A, const Vec6<S>& b) {
  Mat<S, K, K> N = A.transpose().lazyProduct(A);
  Mat<S, K, 1> x = A.transpose().lazyProduct(b);
  for (int j = 0; j < K; ++j) {  // N = L L^T in the lower triangle
    S d = N(j, j);
    for (int k = 0; k < j; ++k) d -= N(j, k) * N(j, k);
    if (!(d > S(0))) return Mat<S, K, 1>::Constant(std::numeric_limits<S>::quiet_NaN());
    N(j, j) = std::sqrt(d);
    for (int i = j + 1; i < K; ++i) {
      S v = N(i, j);
      for (int k = 0; k < j; ++k) v -= N(i, k) * N(j, k);
      N(i, j) = v / N(j, j);
    }
  }
  for (int i = 0; i < K; ++i) {  // L y = x
    for (int k = 0; k < i; ++k) x(i) -= N(i, k) * x(k);
    x(i) /= N(i, i);
  }
  for (int i = K - 1; i >= 0; --i) {  // L^T z = y
    for (int k = i + 1; k < K; ++k) x(i) -= N(k, i) * x(k);
    x(i) /= N(i, i);
  }
  return x;
}

// Least squares of the selected columns of L against rho.
template <typename S, int K>
Mat<S, K, 1> solveColumns(const Epnp<S>& e, const int (&cols)[K]) {
  Mat<S, 6, K> A;
  for (int c = 0; c < K; ++c) A.col(c) = e.L.col(cols[c]);
  return leastSquares<S, K>(A, e.rho);
}

// The three linearisations of the reference code (find_betas_approx_1..3):
// treat the products b_ij of a subset of betas as independent unknowns, then
// read the betas back from the squares and cross terms.
template <typename S>
bool betasApprox(const Epnp<S>& e, int which, Vec4<S>* beta) {
  *beta = Vec4<S>::Zero();
  if (which == 0) {  // N = 4: [b11 b12 b13 b14]
    const Vec4<S> b = solveColumns<S, 4>(e, {0, 1, 3, 6});
    const S s = b(0) < S(0) ? S(-1) : S(1);
    const S b0 = std::sqrt(std::fabs(b(0)));
    if (!(b0 > S(0))) return false;
    *beta << b0, s * b(1) / b0, s * b(2) / b0, s * b(3) / b0;
  } else {  // N = 2: [b11 b12 b22]; N = 3: [b11 b12 b22 b13 b23]
    Mat<S, 5, 1> b = Mat<S, 5, 1>::Zero();
    if (which == 1)
      b.template head<3>() = solveColumns<S, 3>(e, {0, 1, 2});
    else
      b = solveColumns<S, 5>(e, {0, 1, 2, 3, 4});
    S b0, b1;
    if (b(0) < S(0)) {
      b0 = std::sqrt(-b(0));
      b1 = b(2) < S(0) ? std::sqrt(-b(2)) : S(0);
    } else {
      b0 = std::sqrt(b(0));
      b1 = b(2) > S(0) ? std::sqrt(b(2)) : S(0);
    }
    if (b(1) < S(0)) b0 = -b0;
    if (!(std::fabs(b0) > S(0))) return false;
    (*beta)(0) = b0;
    (*beta)(1) = b1;
    if (which == 2) (*beta)(2) = b(3) / b0;
  }
  return beta->allFinite();
}

// Gauss–Newton on the 6 distance constraints |c_a - c_b|^2 = rho over the
// 4 betas (paper §3.3; the reference code does 5 iterations, 10 here since
// the linearisations are rough at n = 4 and an iteration costs ~100 flops).
template <typename S>
void refineBetas(const Epnp<S>& e, Vec4<S>* beta) {
  constexpr int kIterations = 10;
  for (int it = 0; it < kIterations; ++it) {
    const Vec4<S>& b = *beta;
    Mat<S, 6, 4> A;
    Vec6<S> r;
    for (int k = 0; k < 6; ++k) {
      const auto l = e.L.row(k);
      A(k, 0) = S(2) * l(0) * b(0) + l(1) * b(1) + l(3) * b(2) + l(6) * b(3);
      A(k, 1) = l(1) * b(0) + S(2) * l(2) * b(1) + l(4) * b(2) + l(7) * b(3);
      A(k, 2) = l(3) * b(0) + l(4) * b(1) + S(2) * l(5) * b(2) + l(8) * b(3);
      A(k, 3) = l(6) * b(0) + l(7) * b(1) + l(8) * b(2) + S(2) * l(9) * b(3);
      r(k) = e.rho(k) - (l(0) * b(0) * b(0) + l(1) * b(0) * b(1) + l(2) * b(1) * b(1) +
                         l(3) * b(0) * b(2) + l(4) * b(1) * b(2) + l(5) * b(2) * b(2) +
                         l(6) * b(0) * b(3) + l(7) * b(1) * b(3) + l(8) * b(2) * b(3) +
                         l(9) * b(3) * b(3));
    }
    const Vec4<S> step = leastSquares<S, 4>(A, r);
    if (!step.allFinite()) return;
    *beta += step;
  }
}

// The pose from the camera-frame control points sum_i beta_i v_i by absolute
// orientation (Horn / Umeyama: SVD of the cross-covariance). Camera points
// are known up to the sign of beta; flipping it negates the cross-covariance
// and so the sign of det(U V^T), and exactly one sign gives a proper
// rotation — the one whose residual is smaller (by 4 sigma_3). EPnP's own
// rule ("make the first point's depth positive") is replaced by this one so
// that a set whose pixels fit only with the points behind the camera shows
// as such instead of as a mirrored fit. Returns the reprojection error in
// normalised coordinates, or kAllBehind / kMixed (negative) when not every
// point is in front.
constexpr int kAllBehind = -1;
constexpr int kMixed = -2;

template <typename S>
S poseFromBetas(const Epnp<S>& e, const Vec4<S>& beta, PoseCW<S>* pose) {
  const Mat<S, 12, 1> ccs = e.v.lazyProduct(beta);
  auto pointC = [&](int j) {
    Vec3<S> p = Vec3<S>::Zero();
    for (int i = 0; i < 4; ++i) p += e.alpha(i, j) * ccs.template segment<3>(3 * i);
    return p;
  };
  Vec3<S> mean_c = Vec3<S>::Zero(), mean_w = Vec3<S>::Zero();
  for (int j = 0; j < e.n; ++j) {
    mean_c += pointC(j);
    mean_w += e.points[j].X_W;
  }
  mean_c /= S(e.n);
  mean_w /= S(e.n);
  Mat3<S> A = Mat3<S>::Zero();
  for (int j = 0; j < e.n; ++j)
    A.noalias() += (pointC(j) - mean_c).lazyProduct((e.points[j].X_W - mean_w).transpose());
  Eigen::JacobiSVD<Mat3<S>> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3<S> R = svd.matrixU().lazyProduct(svd.matrixV().transpose());
  const S sign = det3(R) < S(0) ? S(-1) : S(1);
  R *= sign;
  const Vec3<S> t = sign * mean_c - R.lazyProduct(mean_w);
  if (!R.allFinite() || !t.allFinite()) return S(kMixed);
  S err = S(0);
  int in_front = 0;
  for (int j = 0; j < e.n; ++j) {
    const Vec3<S> p = R.lazyProduct(e.points[j].X_W) + t;
    if (p(2) > S(0)) {
      ++in_front;
      err += (Vec2<S>(p(0) / p(2), p(1) / p(2)) - e.xn[j]).squaredNorm();
    }
  }
  if (in_front == 0) return kAllBehind;
  if (in_front < e.n) return kMixed;
  pose->q_CW = quatFromRotationMatrix(R);
  pose->t_C = t;
  return err;
}

// The 4 eigenvectors of the smallest eigenvalues of the symmetric M^T M, by
// two-sided Jacobi SVD (V holds them, singular values = eigenvalues
// descending): Eigen's SelfAdjointEigenSolver above 3x3 references the
// heap, fixed-size JacobiSVD does not. v_0 is the smallest. In its own
// frame (noinline) so that the SVD's scratch does not add to epnpPose's.
template <typename S>
__attribute__((noinline)) void nullSpace(const Mat<S, 12, 12>& MtM, Mat<S, 12, 4>* v) {
  const Eigen::JacobiSVD<Mat<S, 12, 12>> svd_m(MtM, Eigen::ComputeFullV);
  for (int k = 0; k < 4; ++k) v->col(k) = svd_m.matrixV().col(11 - k);
}

}  // namespace

template <typename S>
Status epnpPose(const ReferencePoint<S>* points, const Vec2<S>* xn, int n,
                const PrincipalAxes<S>& ax, Starts<S>* starts) {
  Epnp<S> e;
  e.points = points;
  e.xn = xn;
  e.n = n;
  // Control points (paper §3.1): the centroid and one point along each
  // principal axis at one standard deviation. The axes are orthogonal, so
  // the barycentric coordinates are projections onto them, no 3x3 inverse:
  // X - c0 = sum_k alpha_k (c_k - c0), alpha_0 = 1 - sum_k alpha_k.
  Vec3<S> sd;
  for (int k = 0; k < 3; ++k) {
    sd(k) = std::sqrt(ax.variances(k));
    if (!(sd(k) > S(0))) return Status::kDegenerate;
  }
  e.cw[0] = ax.centroid;
  for (int k = 0; k < 3; ++k) e.cw[k + 1] = ax.centroid + sd(k) * ax.axes.col(k);
  for (int j = 0; j < n; ++j) {
    const Vec3<S> d = points[j].X_W - ax.centroid;
    S sum = S(0);
    for (int k = 0; k < 3; ++k) {
      e.alpha(k + 1, j) = ax.axes.col(k).dot(d) / sd(k);
      sum += e.alpha(k + 1, j);
    }
    e.alpha(0, j) = S(1) - sum;
  }

  // M x = 0 with x the camera-frame control points (paper Eq. 7), two rows per
  // point in normalised coordinates (f = 1, c = 0). M^T M (12x12) is
  // accumulated, as in the paper (its cost is O(n), its size fixed).
  Mat<S, 12, 12> MtM = Mat<S, 12, 12>::Zero();
  for (int j = 0; j < n; ++j) {
    Mat<S, 12, 1> m1 = Mat<S, 12, 1>::Zero(), m2 = Mat<S, 12, 1>::Zero();
    for (int i = 0; i < 4; ++i) {
      const S a = e.alpha(i, j);
      m1(3 * i) = a;
      m1(3 * i + 2) = -a * xn[j](0);
      m2(3 * i + 1) = a;
      m2(3 * i + 2) = -a * xn[j](1);
    }
    MtM.noalias() += m1.lazyProduct(m1.transpose());
    MtM.noalias() += m2.lazyProduct(m2.transpose());
  }
  nullSpace(MtM, &e.v);
  computeL(e);

  // Each linearisation, refined, gives a candidate (paper §3.3). The paper
  // keeps the one that reprojects best; here every candidate with all points
  // in front is a start for the refinement, which keeps the best after
  // refinement: at n = 4-5 the linearisations are rough and the best
  // before refinement is not always the best after.
  const int before = starts->count;
  bool all_behind = false;
  for (int which = 0; which < 3; ++which) {
    Vec4<S> beta;
    if (!betasApprox(e, which, &beta)) continue;
    refineBetas(e, &beta);
    PoseCW<S> candidate;
    const S err = poseFromBetas(e, beta, &candidate);
    if (err >= S(0)) starts->add(candidate);
    all_behind = all_behind || err == S(kAllBehind);
  }
  if (starts->count > before) return Status::kOk;
  // No candidate in front: kDegenerate when one puts every point behind the
  // camera (the pixels fit a mirrored scene), kNotConverged when the
  // linearisations only found inconsistent depths (the caller then tries
  // other starts).
  return all_behind ? Status::kDegenerate : Status::kNotConverged;
}

template Status epnpPose<float>(const ReferencePoint<float>*, const Vec2<float>*, int,
                                const PrincipalAxes<float>&, Starts<float>*);
template Status epnpPose<double>(const ReferencePoint<double>*, const Vec2<double>*, int,
                                 const PrincipalAxes<double>&, Starts<double>*);

}  // namespace didslam::pnp
