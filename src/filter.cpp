// The EKF: prediction, joint innovation, batch update, feature add/remove.
#include <didslam/filter.hpp>
#include <didslam/rotation.hpp>
#include <didslam/sinks.hpp>

#include <cmath>
#include <cstring>

#include "dense.hpp"

namespace didslam {

namespace {

using L = StateLayout;

template <typename S>
bool finite(const Eigen::MatrixBase<S>& m) {
  return m.allFinite();
}

}  // namespace

template <typename C>
Status Filter<C>::reset(const CameraState<S>& xv, const CameraCovariance<S>& P_vv) {
  if (!finite(xv) || !finite(P_vv)) return Status::kNonFinite;
  const S qn = xv.template segment<4>(L::kQ).norm();
  if (!(std::fabs(qn - S(1)) < S(1e-3))) return Status::kInvalidArgument;
  // Symmetric and positive definite: factor a copy.
  S chol[L::kCameraDim * L::kCameraDim];
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = 0; r < L::kCameraDim; ++r) {
      if (P_vv(r, c) != P_vv(c, r)) return Status::kNotPositiveDefinite;
      chol[r + c * L::kCameraDim] = P_vv(r, c);
    }
  if (dense::choleskyInPlace(
          MatrixView<S>{chol, L::kCameraDim, L::kCameraDim, L::kCameraDim}) != Status::kOk)
    return Status::kNotPositiveDefinite;

  n_ = 0;
  rows_ = 0;
  for (int i = 0; i < L::kCameraDim; ++i) x_[i] = xv(i);
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = c; r < L::kCameraDim; ++r) Pcol(c)[r] = P_vv(r, c);
  initialised_ = true;
  normaliseQuaternion();
  return Status::kOk;
}

template <typename C>
CameraState<typename C::Scalar> Filter<C>::cameraState() const {
  return Eigen::Map<const CameraState<S>>(x_);
}

template <typename C>
CameraMotion<typename C::Scalar> Filter<C>::motion() const {
  CameraMotion<S> m;
  m.v_W = Eigen::Map<const Vec3<S>>(x_ + L::kV);
  m.w_C = Eigen::Map<const Vec3<S>>(x_ + L::kW);
  return m;
}

template <typename C>
Pose<typename C::Scalar> Filter<C>::pose() const {
  Pose<S> p;
  p.r_WC = Eigen::Map<const Vec3<S>>(x_ + L::kR);
  p.q_WC = Eigen::Map<const Quat<S>>(x_ + L::kQ);
  return p;
}

template <typename C>
Vec6<typename C::Scalar> Filter<C>::feature(int i) const {
  DIDSLAM_ASSERT(i >= 0 && i < n_);
  return Eigen::Map<const Vec6<S>>(x_ + L::feature(i));
}

template <typename C>
void Filter<C>::normaliseQuaternion() {
  // q <- q/|q| with J = (I - q̂ q̂^T)/|q|: P_q,: <- J P_q,:, P_:,q <- P_:,q J^T.
  const int d = dim();
  Eigen::Map<Quat<S>> q(x_ + L::kQ);
  Mat4<S> J;
  q = normalisedQuat<S>(q, &J);
  // Outside the q block, the q rows become J P_q,c (one stored element per
  // pair of mirrored ones: P stays symmetric by construction).
  // Columns before the q block hold their q rows themselves; past it, P(q, c)
  // is row c of the stored q columns.
  for (int c = 0; c < L::kQ; ++c) {
    S* pq = Pcol(c) + L::kQ;
    Vec4<S> col(pq[0], pq[1], pq[2], pq[3]);
    const Vec4<S> out = J.lazyProduct(col);
    for (int k = 0; k < 4; ++k) pq[k] = out(k);
  }
  S* const q0 = Pcol(L::kQ);
  S* const q1 = Pcol(L::kQ + 1);
  S* const q2 = Pcol(L::kQ + 2);
  S* const q3 = Pcol(L::kQ + 3);
  for (int c = L::kQ + 4; c < d; ++c) {
    Vec4<S> col(q0[c], q1[c], q2[c], q3[c]);
    const Vec4<S> out = J.lazyProduct(col);
    q0[c] = out(0);
    q1[c] = out(1);
    q2[c] = out(2);
    q3[c] = out(3);
  }
  // The q block becomes (J P_qq) J^T, J P_qq formed column by column as
  // above, then symmetrised.
  Mat4<S> JPqq;
  for (int c = 0; c < 4; ++c) {
    Vec4<S> col(Pat(L::kQ, L::kQ + c), Pat(L::kQ + 1, L::kQ + c), Pat(L::kQ + 2, L::kQ + c),
                Pat(L::kQ + 3, L::kQ + c));
    const Vec4<S> JPc = J.lazyProduct(col);
    for (int k = 0; k < 4; ++k) JPqq(k, c) = JPc(k);
  }
  Mat4<S> out = JPqq.lazyProduct(J.transpose());
  out = (out + out.transpose()).eval() * S(0.5);
  for (int c = 0; c < 4; ++c)
    for (int r = c; r < 4; ++r) Pcol(L::kQ + c)[L::kQ + r] = out(r, c);
}

template <typename C>
Status Filter<C>::predict(S dt, const MotionNoise<S>& noise) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!std::isfinite(dt) || !(dt > S(0)) || !std::isfinite(noise.sigma_a) ||
      !std::isfinite(noise.sigma_alpha) || noise.sigma_a < S(0) || noise.sigma_alpha < S(0))
    return Status::kInvalidArgument;

  Mat<S, 13, 13> F;
  Mat<S, 13, 6> G;
  const CameraState<S> xv_new = predictCameraState<S>(cameraState(), dt, &F, &G);
  CameraCovariance<S> Pvv;
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = 0; r < L::kCameraDim; ++r) Pvv(r, c) = Pat(r, c);
  // Eq. 7, camera block: F P_vv F^T + G Q G^T.
  const Mat6<S> Q = impulseCovariance(noise, dt);
  CameraCovariance<S> Pvv_new =
      F.lazyProduct(Pvv).lazyProduct(F.transpose()) + G.lazyProduct(Q).lazyProduct(G.transpose());
  if (!finite(xv_new) || !finite(Pvv_new)) return Status::kNonFinite;
  Pvv_new = (Pvv_new + Pvv_new.transpose()).eval() * S(0.5);

  // Only the camera block of the full F differs from identity (Eq. 6), so
  // P_vy' = F_v P_vy column by column and P_yy is untouched: O(13² n).
  // P_vy is stored as row c of the camera columns (P_yv, lower triangle).
  const int d = dim();
  S* pv[L::kCameraDim];
  for (int r = 0; r < L::kCameraDim; ++r) pv[r] = Pcol(r);
  for (int c = L::kCameraDim; c < d; ++c) {
    S Pvc[L::kCameraDim];
    for (int r = 0; r < L::kCameraDim; ++r) Pvc[r] = pv[r][c];
    Eigen::Map<Mat<S, 13, 1>> col(Pvc);
    const Mat<S, 13, 1> out = F.lazyProduct(col);
    for (int r = 0; r < L::kCameraDim; ++r) pv[r][c] = out(r);
  }
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = c; r < L::kCameraDim; ++r) Pcol(c)[r] = Pvv_new(r, c);
  for (int i = 0; i < L::kCameraDim; ++i) x_[i] = xv_new(i);
  rows_ = 0;  // any cached innovation is stale now
  normaliseQuaternion();
  return Status::kOk;
}

template <typename C>
Status Filter<C>::addMotionNoise(S dt, const MotionNoise<S>& extra) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!std::isfinite(dt) || !(dt > S(0)) || !std::isfinite(extra.sigma_a) ||
      !std::isfinite(extra.sigma_alpha) || extra.sigma_a < S(0) || extra.sigma_alpha < S(0))
    return Status::kInvalidArgument;
  // The state predict() started from: r - v dt and q (x) q(w dt)^-1.
  CameraState<S> before = cameraState();
  const Vec3<S> w = before.template segment<3>(L::kW);
  before.template segment<3>(L::kR) -= before.template segment<3>(L::kV) * dt;
  const Quat<S> q = before.template segment<4>(L::kQ);
  before.template segment<4>(L::kQ) = quatMultiply(q, quatFromRotationVector<S>(-w * dt, nullptr));
  Mat<S, 13, 6> G;
  static_cast<void>(predictCameraState<S>(before, dt, nullptr, &G));
  // predict() renormalised q with its Jacobian; so is the noise added here
  // (else it would put variance along q itself, which a unit q has none of).
  Mat4<S> J_norm;
  static_cast<void>(normalisedQuat<S>(q, &J_norm));
  G.template middleRows<4>(L::kQ) = (J_norm * G.template middleRows<4>(L::kQ)).eval();
  // G Q G^T with Q = diag(sigma_a² dt² I3, sigma_alpha² dt² I3), as
  // impulseCovariance has it: the lower triangle as plain sums (the least
  // code on a microcontroller), into P only once all of it is finite.
  const S qa = extra.sigma_a * extra.sigma_a * dt * dt;
  const S qw = extra.sigma_alpha * extra.sigma_alpha * dt * dt;
  S add[L::kCameraDim * (L::kCameraDim + 1) / 2];
  int k = 0;
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = c; r < L::kCameraDim; ++r, ++k) {
      S sum = S(0);
      for (int j = 0; j < 6; ++j) sum += G(r, j) * G(c, j) * (j < 3 ? qa : qw);
      if (!std::isfinite(sum)) return Status::kNonFinite;
      add[k] = sum;
    }
  k = 0;
  for (int c = 0; c < L::kCameraDim; ++c)
    for (int r = c; r < L::kCameraDim; ++r) Pcol(c)[r] += add[k++];
  rows_ = 0;  // any cached innovation is stale now
  return Status::kOk;
}

template <typename C>
Status Filter<C>::predictMeasurement(int i, const CameraModel<S>& camera,
                                     Measurement<S>& out) const {
  if (!initialised_ || i < 0 || i >= n_) return Status::kNotFound;
  Vec2<S> h;
  FeatureJacobian<S> J;
  const Mat<S, 7, 1> pose_vector = Eigen::Map<const Mat<S, 7, 1>>(x_ + L::kR);
  const Status st = predictFeaturePixel(camera, pose_vector, motion(), feature(i), h, &J);
  if (st != Status::kOk) return st;
  if (!finite(J.J_h_pose) || !finite(J.J_h_yi)) return Status::kNonFinite;
  out.feature = i;
  out.h = h;
  out.J = J;
  return Status::kOk;
}

template <typename C>
Mat2<typename C::Scalar> Filter<C>::measurementCovariance(const Measurement<S>& meas) const {
  DIDSLAM_ASSERT(meas.feature >= 0 && meas.feature < n_);
  // H_i's 13 non-zero columns: the pose's and y_i's, so P's block over them
  // is read from the stored pose columns (the pose block and the rows of
  // y_i) and from y_i's own columns.
  constexpr int kP = L::kPoseDim;
  constexpr int kF = L::kFeatureDim;
  static_assert(L::kR == 0, "the pose block is the first");
  const int off = L::feature(meas.feature);
  Mat<S, 2, 13> H;
  H.template leftCols<7>() = meas.J.J_h_pose;
  H.template rightCols<6>() = meas.J.J_h_yi;
  Mat<S, 13, 13> Pb;
  for (int c = 0; c < kP; ++c) {
    const S* pc = Pcol(c);
    for (int r = c; r < kP; ++r) Pb(r, c) = Pb(c, r) = pc[r];
    for (int f = 0; f < kF; ++f) Pb(kP + f, c) = Pb(c, kP + f) = pc[off + f];
  }
  for (int g = 0; g < kF; ++g) {
    const S* pc = Pcol(off + g);
    for (int f = g; f < kF; ++f) Pb(kP + f, kP + g) = Pb(kP + g, kP + f) = pc[off + f];
  }
  Mat2<S> Si = H.lazyProduct(Pb).lazyProduct(H.transpose());
  Si(0, 1) = Si(1, 0) = S(0.5) * (Si(0, 1) + Si(1, 0));
  Si(0, 0) += meas.sigma_px(0) * meas.sigma_px(0);
  Si(1, 1) += meas.sigma_px(1) * meas.sigma_px(1);
  return Si;
}

template <typename C>
Mat<typename C::Scalar, 7, 7> Filter<C>::poseCovariance() const {
  Mat<S, 7, 7> out;
  for (int c = 0; c < 7; ++c)
    for (int r = 0; r < 7; ++r) out(r, c) = Pat(L::kR + r, L::kR + c);
  return out;
}

template <typename C>
void Filter<C>::formPHtColumns(const FeatureJacobian<S>& J, int slot, S* col0, S* col1) const {
  // Columns 2j, 2j + 1 of P H^T, dim x 2m: H_j is non-zero only in the pose columns and in y_j's,
  // so column 2j+a is P_:,pose J_pose^T + P_:,y_j J_y^T — O(dim · 13) each.
  // Each element gets exactly the sums subtractCombination over the 7 full
  // pose columns, then over y_j's 6, would give it; only the reading of the
  // columns from the stored lower triangle is split: the rows below a block
  // straight down its stored columns, the small diagonal block copied out,
  // and, for y_j, the rows above its block across the stored triangle,
  // where the 6 values of each row are adjacent.
  const int d = dim();
  constexpr int kP = L::kPoseDim;
  constexpr int kF = L::kFeatureDim;
  static_assert(L::kR == 0, "the pose block is the first");
  S Ppp[kP * kP];  // P_pose,pose, column-major
  for (int c = 0; c < kP; ++c)
    for (int r = c; r < kP; ++r) Ppp[r + kP * c] = Ppp[c + kP * r] = Pcol(c)[r];
  const S* pose_cols[kP];
  for (int p = 0; p < kP; ++p) pose_cols[p] = Pcol(L::kR + p);
  const int off = L::feature(slot);
  // The weights negated (exactly) so the shared subtracting kernel adds.
  S neg_pose[2 * kP];
  S neg_y[2 * kF];
  for (int p = 0; p < kP; ++p)
    for (int a = 0; a < 2; ++a) neg_pose[a + 2 * p] = -J.J_h_pose(a, p);
  for (int f = 0; f < kF; ++f)
    for (int a = 0; a < 2; ++a) neg_y[a + 2 * f] = -J.J_h_yi(a, f);
  S Pyy[kF * kF];  // P_yj,yj, column-major
  for (int c = 0; c < kF; ++c)
    for (int r = c; r < kF; ++r) Pyy[r + kF * c] = Pyy[c + kF * r] = Pcol(off + c)[off + r];
  const S* y_cols[kF];
  for (int f = 0; f < kF; ++f) y_cols[f] = Pcol(off + f);
  // Both columns at once, each P value loaded once for the two (the same
  // sums, in the same order, as one column at a time).
  for (int r = 0; r < d; ++r) col0[r] = col1[r] = S(0);
  dense::subtractCombination2<S>(col0, col1, Ppp, kP, neg_pose, neg_pose + 1, 2, kP, 0, kP);
  dense::subtractCombinationColumns2<S>(col0, col1, pose_cols, neg_pose, neg_pose + 1, 2, kP, kP,
                                        d);
  dense::subtractCombination2<S>(col0 + off, col1 + off, Pyy, kF, neg_y, neg_y + 1, 2, kF, 0,
                                 kF);
  dense::subtractCombinationColumns2<S>(col0, col1, y_cols, neg_y, neg_y + 1, 2, kF, off + kF, d);
  // Rows above y_j's block: P(r, off + f) = P(off + f, r), adjacent in f
  // in stored column r. Copied, a block of rows at a time, into contiguous
  // columns, so the shared kernel sums them as it sums a stored column.
  constexpr int kBlock = 32;
  S rows_above[kF * kBlock];
  const S* v = P_ + off;  // Pcol(r) + off, stepping by the column length
  for (int r0 = 0; r0 < off; r0 += kBlock) {
    const int nb = off - r0 < kBlock ? off - r0 : kBlock;
    for (int i = 0; i < nb; ++i) {
      for (int f = 0; f < kF; ++f) rows_above[f * kBlock + i] = v[f];
      v += kMaxDim - 1 - (r0 + i);
    }
    dense::subtractCombination2<S>(col0 + r0, col1 + r0, rows_above, kBlock, neg_y, neg_y + 1,
                                   2, kF, 0, nb);
  }
}

template <typename C>
Status Filter<C>::computeInnovation(const Measurement<S>* meas, int m) {
  if (!initialised_ || meas == nullptr || m < 1 || m > kMaxMeasurements)
    return Status::kInvalidArgument;
  bool used[kMaxFeatures] = {};
  for (int j = 0; j < m; ++j) {
    const Measurement<S>& mj = meas[j];
    if (mj.feature < 0 || mj.feature >= n_ || used[mj.feature]) return Status::kInvalidArgument;
    used[mj.feature] = true;
    if (!finite(mj.z) || !finite(mj.h) || !finite(mj.J.J_h_pose) || !finite(mj.J.J_h_yi) ||
        !finite(mj.sigma_px))
      return Status::kNonFinite;
    if (!(mj.sigma_px(0) > S(0)) || !(mj.sigma_px(1) > S(0))) return Status::kInvalidArgument;
  }
  const int k = 2 * m;
  // The Jacobians are kept so that update() can form P H^T's columns again
  // where the scratch was lent (lendScratchDuringInnovation).
  for (int j = 0; j < m; ++j) {
    innovation_J_[j] = meas[j].J;
    innovation_slot_[j] = meas[j].feature;
  }
  first_lent_column_ = kMaxRows;
  for (int j = 0; j < m; ++j)
    formPHtColumns(innovation_J_[j], innovation_slot_[j], &PHt_[(2 * j) * kMaxDim],
                   &PHt_[(2 * j + 1) * kMaxDim]);
  // S = H (P H^T) + R (Eq. 10): row block i of H picks the pose rows and
  // y_i's rows of P H^T. Lower triangle, then mirrored.
  for (int i = 0; i < m; ++i) {
    const Measurement<S>& mi = meas[i];
    const int off = L::feature(mi.feature);
    for (int a = 0; a < 2; ++a) {
      const int row = 2 * i + a;
      for (int col = 0; col <= row; ++col) {
        const S* ph = &PHt_[col * kMaxDim];
        S s = S(0);
        for (int p = 0; p < L::kPoseDim; ++p) s += mi.J.J_h_pose(a, p) * ph[L::kR + p];
        for (int f = 0; f < L::kFeatureDim; ++f) s += mi.J.J_h_yi(a, f) * ph[off + f];
        S_[row + col * kMaxRows] = s;
      }
      S_[row + row * kMaxRows] += mi.sigma_px(a) * mi.sigma_px(a);
      g_[row] = mi.z(a) - mi.h(a);
    }
  }
  dense::mirrorLowerToUpper(MatrixView<S>{S_, k, k, kMaxRows});
  if (!dense::allFinite(g_, k)) return Status::kNonFinite;
  rows_ = k;
  return Status::kOk;
}

template <typename C>
Status Filter<C>::update(const std::uint8_t* accepted) {
  if (!initialised_ || rows_ == 0) return Status::kInvalidArgument;
  const int d = dim();
  const int m = rows_ / 2;
  // Rows of the accepted set A, in measurement order.
  int idx[kMaxRows];
  int ka = 0;
  for (int j = 0; j < m; ++j)
    if (accepted == nullptr || accepted[j] != 0) {
      idx[ka++] = 2 * j;
      idx[ka++] = 2 * j + 1;
    }
  if (ka == 0) return Status::kInvalidArgument;

  // Factor S_AA = L L^T in place, in the lower triangle of S. A's rows and
  // columns are first compacted to the top left: idx only grows (idx[c] >= c),
  // so in column-major order no entry is overwritten before it is read. Only
  // the lower triangle and the diagonal are written; the strict upper
  // triangle still holds S (computeInnovation mirrored it), and dx_ (free
  // until the state correction below) keeps the diagonal, so a failed
  // factorisation restores S and leaves the filter as it was.
  static_assert(kMaxDim >= kMaxRows, "dx_ holds S's diagonal");
  S* const diag = dx_;
  for (int r = 0; r < 2 * m; ++r) diag[r] = S_[r + r * kMaxRows];
  MatrixView<S> Lv{S_, ka, ka, kMaxRows};
  for (int c = 0; c < ka; ++c)
    for (int r = c; r < ka; ++r) Lv(r, c) = S_[idx[r] + idx[c] * kMaxRows];
  if (dense::choleskyInPlace(Lv) != Status::kOk) {
    for (int c = 0; c < 2 * m; ++c) {
      S_[c + c * kMaxRows] = diag[c];
      for (int r = c + 1; r < 2 * m; ++r) S_[r + c * kMaxRows] = S_[c + r * kMaxRows];
    }
    return Status::kNotPositiveDefinite;
  }
  for (int r = 0; r < ka; ++r) w_[r] = g_[idx[r]];
  dense::solveLowerInPlace<S>(Lv, w_);  // w = L^-1 g_A

  // The accepted columns of P H^T to the front: compacted (columns only
  // move left, so in order this is safe), or formed again from the kept
  // Jacobians, with the same sums, where the scratch was lent meanwhile (a
  // column written at c < idx[c] is never a later source). Then
  // X = P H_A^T L^-T; W S_AA W^T = X X^T and W g_A = X w, so no inverse is
  // ever formed.
  for (int c = 0; c < ka; c += 2) {
    if (idx[c] + 1 >= first_lent_column_) {
      const int j = idx[c] / 2;
      formPHtColumns(innovation_J_[j], innovation_slot_[j], &PHt_[c * kMaxDim],
                     &PHt_[(c + 1) * kMaxDim]);
    } else if (idx[c] != c) {
      std::memcpy(&PHt_[c * kMaxDim], &PHt_[idx[c] * kMaxDim], sizeof(S) * d);
      std::memcpy(&PHt_[(c + 1) * kMaxDim], &PHt_[(idx[c] + 1) * kMaxDim], sizeof(S) * d);
    }
  }
  MatrixView<S> X{PHt_, d, ka, kMaxDim};
  dense::solveRightLowerTransposeInPlace<S>(Lv, X);
  rows_ = 0;  // the innovation is consumed (P H^T was overwritten)
  if (!dense::allFinite(w_, ka)) return Status::kNonFinite;
  for (int c = 0; c < ka; ++c)
    if (!dense::allFinite(&X(0, c), d)) return Status::kNonFinite;

  // Eq. 13: x += W g_A = X w.
  for (int r = 0; r < d; ++r) dx_[r] = S(0);
  for (int c = 0; c < ka; ++c) {
    const S wc = w_[c];
    const S* xc = &X(0, c);
    for (int r = 0; r < d; ++r) dx_[r] += xc[r] * wc;
  }
  for (int r = 0; r < d; ++r) x_[r] += dx_[r];

  // Eq. 14: P -= X X^T on the stored lower triangle (the O(dim² · 2|A|)
  // cost).
  dense::subtractLowerOuterProductPacked<S>(P_, kMaxDim, X);
  normaliseQuaternion();
  return Status::kOk;
}

template <typename C>
Status Filter<C>::addFeature(const Vec6<S>& y, const Mat<S, 6, 13>& J, const Mat6<S>& P_extra,
                             int* slot) {
  return addFeature(y, J, -1, Mat6<S>::Zero(), P_extra, slot);
}

template <typename C>
Status Filter<C>::addFeature(const Vec6<S>& y, const Mat<S, 6, 13>& J, int source,
                             const Mat6<S>& J_src, const Mat6<S>& P_extra, int* slot) {
  if (!initialised_) return Status::kInvalidArgument;
  if (source < -1 || source >= n_) return Status::kNotFound;
  if (n_ >= kMaxFeatures) return Status::kCapacityExceeded;
  if (!finite(y) || !finite(J) || !finite(J_src) || !finite(P_extra)) return Status::kNonFinite;
  // With y_new depending on the state only through J_u (below), the new P
  // stays SPD iff P_extra is SPD (it is the Schur complement of the new block).
  S chol[36];
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) {
      if (P_extra(r, c) != P_extra(c, r)) return Status::kNotPositiveDefinite;
      chol[r + 6 * c] = P_extra(r, c);
    }
  if (dense::choleskyInPlace(MatrixView<S>{chol, 6, 6, 6}) != Status::kOk)
    return Status::kNotPositiveDefinite;

  const int d = dim();
  const int off = L::feature(n_);
  // The inputs u: the camera state (13) and, with a source, its six values;
  // J_u = [J, J_src] and the rows of P they index.
  constexpr int kV = L::kCameraDim;
  constexpr int kU = kV + L::kFeatureDim;
  const int nu = source >= 0 ? kU : kV;
  int rows_u[kU];
  S Ju[6][kU];
  for (int a = 0; a < nu; ++a) {
    rows_u[a] = a < kV ? a : L::feature(source) + (a - kV);
    for (int r = 0; r < 6; ++r) Ju[r][a] = a < kV ? J(r, a) : J_src(r, a - kV);
  }
  // Cross-covariance J_u P_u,c for every column c of the state: one
  // 6 x nu by nu-vector product each.
  S Puu[kU][kU];
  for (int a = 0; a < nu; ++a)
    for (int b = 0; b < nu; ++b) Puu[a][b] = Pat(rows_u[a], rows_u[b]);
  for (int c = 0; c < d; ++c) {
    S Puc[kU];
    for (int a = 0; a < nu; ++a) Puc[a] = Pat(rows_u[a], c);
    for (int r = 0; r < 6; ++r) {
      S sum = S(0);
      for (int a = 0; a < nu; ++a) sum += Ju[r][a] * Puc[a];
      Pcol(c)[off + r] = sum;
    }
  }
  // The new block J_u P_uu J_u^T + P_extra, symmetric by construction.
  S JP[6][kU];
  for (int r = 0; r < 6; ++r)
    for (int b = 0; b < nu; ++b) {
      S sum = S(0);
      for (int a = 0; a < nu; ++a) sum += Ju[r][a] * Puu[a][b];
      JP[r][b] = sum;
    }
  for (int c = 0; c < 6; ++c)
    for (int r = c; r < 6; ++r) {
      S sum = S(0), mirror = S(0);
      for (int b = 0; b < nu; ++b) {
        sum += JP[r][b] * Ju[c][b];
        mirror += JP[c][b] * Ju[r][b];
      }
      Pcol(off + c)[off + r] = S(0.5) * (sum + mirror) + S(0.5) * (P_extra(r, c) + P_extra(c, r));
    }
  for (int r = 0; r < 6; ++r) x_[off + r] = y(r);
  if (slot) *slot = n_;
  ++n_;
  rows_ = 0;
  return Status::kOk;
}

template <typename C>
Status Filter<C>::resetVelocities(S sigma_v, S sigma_w) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!(sigma_v > S(0)) || !(sigma_w > S(0)) || !std::isfinite(sigma_v) || !std::isfinite(sigma_w))
    return Status::kInvalidArgument;
  // Zeroing whole rows and columns keeps P symmetric positive semi-definite
  // (what remains is a principal block), and the new diagonal makes the
  // velocity block definite again.
  const int d = dim();
  for (int k = L::kV; k < L::kCameraDim; ++k) {
    x_[k] = S(0);
    for (int j = 0; j < d; ++j) {
      Pat(k, j) = S(0);
      Pat(j, k) = S(0);
    }
    Pat(k, k) = k < L::kW ? sigma_v * sigma_v : sigma_w * sigma_w;
  }
  rows_ = 0;
  return Status::kOk;
}

template <typename C>
Status Filter<C>::removeFeature(int i) {
  if (!initialised_ || i < 0 || i >= n_) return Status::kNotFound;
  const int d = dim();
  const int off = L::feature(i);
  constexpr int kF = L::kFeatureDim;
  // Compaction (SPEC §8): drop rows/columns [off, off+6) of the stored lower
  // triangle. A column before the block keeps its place; its rows past the
  // block move up. A column past the block moves to the column 6 before it
  // (stored column c' takes rows c'.. of old column c' + 6's rows c' + 6..).
  // Columns move in increasing order, each within its own column's storage,
  // and the columns still to be read lie further on.
  for (int c = 0; c < off; ++c) {
    S* col = Pcol(c);
    std::memmove(col + off, col + off + kF, sizeof(S) * (d - off - kF));
  }
  for (int c = off + kF; c < d; ++c) {
    const int dst = c - kF;
    std::memmove(Pcol(dst) + dst, Pcol(c) + c, sizeof(S) * (d - c));
  }
  std::memmove(x_ + off, x_ + off + kF, sizeof(S) * (d - off - kF));
  --n_;
  rows_ = 0;
  return Status::kOk;
}

template class Filter<ConfigF>;
template class Filter<ConfigD>;

}  // namespace didslam
