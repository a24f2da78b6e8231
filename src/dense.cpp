// Cholesky and triangular solves over column-major views.
#include "dense.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include <didslam/sinks.hpp>

namespace didslam::dense {

template <typename S>
Status choleskyInPlace(MatrixView<S> A) {
  const int n = A.rows;
  // Left-looking by columns: column j (rows j..n-1) receives the axpys
  // -A(j,k) * A(j.., k) of the finished columns k < j (in blocks, see
  // subtractCombination), then is scaled by its pivot. The inner loop runs
  // down contiguous columns and vectorises.
  for (int j = 0; j < n; ++j) {
    S* cj = &A(0, j);  // columns k < j and j never overlap
    subtractCombination<S>(cj, A.data, A.stride, &A(j, 0), A.stride, j, j, n);
    const S d = cj[j];
    if (!(d > S(0)) || !std::isfinite(d)) return Status::kNotPositiveDefinite;
    const S ljj = std::sqrt(d);
    cj[j] = ljj;
    const S inv = S(1) / ljj;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
  }
  return Status::kOk;
}

// Column-oriented: each step is an axpy down a contiguous column of L. b and
// L never overlap (restrict), so it vectorises; an axpy's elements are
// independent, so that changes no rounding.
template <typename S>
void solveLowerInPlace(ConstMatrixView<S> L, S* b) {
  const int n = L.rows;
  S* __restrict x = b;
  for (int j = 0; j < n; ++j) {
    const S* __restrict col = &L(0, j);
    const S bj = x[j] / col[j];
    x[j] = bj;
    for (int i = j + 1; i < n; ++i) x[i] -= col[i] * bj;
  }
}

// Each step is a dot product of the solved tail of b with a contiguous
// column of L, summed in four interleaved partial sums (k = i+1+4t+c for
// lane c) so that it vectorises without reassociation by the compiler; the
// order is fixed, so the result is the same run after run.
template <typename S>
void solveLowerTransposeInPlace(ConstMatrixView<S> L, S* b) {
  const int n = L.rows;
  for (int i = n - 1; i >= 0; --i) {
    const S* __restrict col = &L(0, i);
    const S* __restrict x = b;
    S s0 = S(0), s1 = S(0), s2 = S(0), s3 = S(0);
    int k = i + 1;
    for (; k + 4 <= n; k += 4) {
      s0 += col[k] * x[k];
      s1 += col[k + 1] * x[k + 1];
      s2 += col[k + 2] * x[k + 2];
      s3 += col[k + 3] * x[k + 3];
    }
    for (; k < n; ++k) s0 += col[k] * x[k];
    b[i] = (b[i] - ((s0 + s1) + (s2 + s3))) / col[i];
  }
}

// y[r] -= sum_{k < kn} X(r, k) b_k for r in [begin, end), where column k of X
// starts at x + k * ldx and b_k = b[k * ldb]. The terms are taken eight (then
// two, then one) at a time so that y is loaded and stored once per block
// instead of once per term: the loop body is then mostly multiplies and adds,
// which the compiler vectorises (SSE2 on x86-64, NEON where enabled). Within a
// block the products are summed first, so the result differs from the
// one-term-at-a-time order in rounding only. y must not overlap the kn
// columns of X.
// A column of X in a block of eight: restrict, so that the vectoriser knows
// the columns and the output do not overlap.
template <typename S>
using Column = const S* __restrict;

// Calls body(x_k, ..., x_{k+7}) with columns k..k+7 of X (column j at
// x + j * ldx): the block both kernels below are made of.
template <typename S, typename Body>
inline void withEightColumns(const S* x, int ldx, int k, Body&& body) {
  const S* x0 = x + k * ldx;
  body(x0, x0 + ldx, x0 + 2 * ldx, x0 + 3 * ldx, x0 + 4 * ldx, x0 + 5 * ldx, x0 + 6 * ldx,
       x0 + 7 * ldx);
}

template <typename S>
void subtractCombination(S* __restrict y, const S* x, int ldx, const S* b, int ldb, int kn,
                         int begin, int end) {
  DIDSLAM_ASSERT(kn >= 0 && begin <= end);
  int k = 0;
  for (; k + 8 <= kn; k += 8) {
    const S* bk = b + k * ldb;
    const S b0 = bk[0], b1 = bk[ldb], b2 = bk[2 * ldb], b3 = bk[3 * ldb];
    const S b4 = bk[4 * ldb], b5 = bk[5 * ldb], b6 = bk[6 * ldb], b7 = bk[7 * ldb];
    withEightColumns(x, ldx, k, [&](Column<S> x0, Column<S> x1, Column<S> x2, Column<S> x3,
                                    Column<S> x4, Column<S> x5, Column<S> x6, Column<S> x7) {
      for (int r = begin; r < end; ++r)
        y[r] -= ((x0[r] * b0 + x1[r] * b1) + (x2[r] * b2 + x3[r] * b3)) +
                ((x4[r] * b4 + x5[r] * b5) + (x6[r] * b6 + x7[r] * b7));
    });
  }
  for (; k + 2 <= kn; k += 2) {
    const S* __restrict x0 = x + k * ldx;
    const S* __restrict x1 = x0 + ldx;
    const S b0 = b[k * ldb], b1 = b[(k + 1) * ldb];
    for (int r = begin; r < end; ++r) y[r] -= x0[r] * b0 + x1[r] * b1;
  }
  for (; k < kn; ++k) {
    const S* __restrict x0 = x + k * ldx;
    const S b0 = b[k * ldb];
    for (int r = begin; r < end; ++r) y[r] -= x0[r] * b0;
  }
}

// Each column of X is loaded once for both outputs (measured under
// callgrind: 5 % fewer instructions in the rank-k update at N_max 32 — the
// loads were not its bottleneck).
template <typename S>
void subtractCombination2(S* __restrict y0, S* __restrict y1, const S* x, int ldx, const S* b0,
                          const S* b1, int ldb, int kn, int begin, int end) {
  int k = 0;
  for (; k + 8 <= kn; k += 8) {
    const S* p = b0 + k * ldb;
    const S* q = b1 + k * ldb;
    const S p0 = p[0], p1 = p[ldb], p2 = p[2 * ldb], p3 = p[3 * ldb];
    const S p4 = p[4 * ldb], p5 = p[5 * ldb], p6 = p[6 * ldb], p7 = p[7 * ldb];
    const S q0 = q[0], q1 = q[ldb], q2 = q[2 * ldb], q3 = q[3 * ldb];
    const S q4 = q[4 * ldb], q5 = q[5 * ldb], q6 = q[6 * ldb], q7 = q[7 * ldb];
    withEightColumns(x, ldx, k, [&](Column<S> x0, Column<S> x1, Column<S> x2, Column<S> x3,
                                    Column<S> x4, Column<S> x5, Column<S> x6, Column<S> x7) {
      for (int r = begin; r < end; ++r) {
        const S v0 = x0[r], v1 = x1[r], v2 = x2[r], v3 = x3[r];
        const S v4 = x4[r], v5 = x5[r], v6 = x6[r], v7 = x7[r];
        y0[r] -= ((v0 * p0 + v1 * p1) + (v2 * p2 + v3 * p3)) +
                 ((v4 * p4 + v5 * p5) + (v6 * p6 + v7 * p7));
        y1[r] -= ((v0 * q0 + v1 * q1) + (v2 * q2 + v3 * q3)) +
                 ((v4 * q4 + v5 * q5) + (v6 * q6 + v7 * q7));
      }
    });
  }
  for (; k + 2 <= kn; k += 2) {
    const S* __restrict x0 = x + k * ldx;
    const S* __restrict x1 = x0 + ldx;
    const S p0 = b0[k * ldb], p1 = b0[(k + 1) * ldb];
    const S q0 = b1[k * ldb], q1 = b1[(k + 1) * ldb];
    for (int r = begin; r < end; ++r) {
      const S v0 = x0[r], v1 = x1[r];
      y0[r] -= v0 * p0 + v1 * p1;
      y1[r] -= v0 * q0 + v1 * q1;
    }
  }
  for (; k < kn; ++k) {
    const S* __restrict x0 = x + k * ldx;
    const S p0 = b0[k * ldb], q0 = b1[k * ldb];
    for (int r = begin; r < end; ++r) {
      const S v0 = x0[r];
      y0[r] -= v0 * p0;
      y1[r] -= v0 * q0;
    }
  }
}

template <typename S>
void solveRightLowerTransposeInPlace(ConstMatrixView<S> L, MatrixView<S> X) {
  // Y L^T = X  <=>  column j of Y: (X_j - sum_{k<j} Y_k L(j,k)) / L(j,j).
  // The finished columns k < j are the terms; row j of L their weights.
  const int n = L.rows;
  const int rows = X.rows;
  for (int j = 0; j < n; ++j) {
    S* xj = &X(0, j);
    subtractCombination<S>(xj, X.data, X.stride, &L(j, 0), L.stride, j, 0, rows);
    const S inv = S(1) / L(j, j);
    for (int r = 0; r < rows; ++r) xj[r] *= inv;
  }
}

template <typename S>
void subtractLowerOuterProductPacked(S* A, int capacity, ConstMatrixView<S> X) {
  // Column c of the lower triangle: A(c.., c) -= sum_k X(c.., k) X(c, k);
  // the weights X(c, k) are row c of X. a(c)[r] is A(r, c) for r >= c.
  const int n = X.rows;
  DIDSLAM_ASSERT(n <= capacity);
  auto a = [&](int c) { return A + packedColumnBase(c, capacity); };
  // Columns in pairs: A(c, c) alone, then rows c+1.. of columns c and c+1.
  int c = 0;
  for (; c + 1 < n; c += 2) {
    subtractCombination<S>(a(c), X.data, X.stride, &X(c, 0), X.stride, X.cols, c, c + 1);
    subtractCombination2<S>(a(c), a(c + 1), X.data, X.stride, &X(c, 0), &X(c + 1, 0), X.stride,
                            X.cols, c + 1, n);
  }
  if (c < n) subtractCombination<S>(a(c), X.data, X.stride, &X(c, 0), X.stride, X.cols, c, n);
}

template <typename S>
void subtractCombinationColumns2(S* __restrict y0, S* __restrict y1, const S* const* x,
                                 const S* b0, const S* b1, int ldb, int kn, int begin, int end) {
  // subtractCombination2's blocks and sums, column k of X at x[k].
  DIDSLAM_ASSERT(kn >= 0 && begin <= end);
  int k = 0;
  for (; k + 8 <= kn; k += 8) {
    const S* __restrict x0 = x[k];
    const S* __restrict x1 = x[k + 1];
    const S* __restrict x2 = x[k + 2];
    const S* __restrict x3 = x[k + 3];
    const S* __restrict x4 = x[k + 4];
    const S* __restrict x5 = x[k + 5];
    const S* __restrict x6 = x[k + 6];
    const S* __restrict x7 = x[k + 7];
    const S* p = b0 + k * ldb;
    const S* q = b1 + k * ldb;
    const S p0 = p[0], p1 = p[ldb], p2 = p[2 * ldb], p3 = p[3 * ldb];
    const S p4 = p[4 * ldb], p5 = p[5 * ldb], p6 = p[6 * ldb], p7 = p[7 * ldb];
    const S q0 = q[0], q1 = q[ldb], q2 = q[2 * ldb], q3 = q[3 * ldb];
    const S q4 = q[4 * ldb], q5 = q[5 * ldb], q6 = q[6 * ldb], q7 = q[7 * ldb];
    for (int r = begin; r < end; ++r) {
      const S v0 = x0[r], v1 = x1[r], v2 = x2[r], v3 = x3[r];
      const S v4 = x4[r], v5 = x5[r], v6 = x6[r], v7 = x7[r];
      y0[r] -= ((v0 * p0 + v1 * p1) + (v2 * p2 + v3 * p3)) +
               ((v4 * p4 + v5 * p5) + (v6 * p6 + v7 * p7));
      y1[r] -= ((v0 * q0 + v1 * q1) + (v2 * q2 + v3 * q3)) +
               ((v4 * q4 + v5 * q5) + (v6 * q6 + v7 * q7));
    }
  }
  for (; k + 2 <= kn; k += 2) {
    const S* __restrict x0 = x[k];
    const S* __restrict x1 = x[k + 1];
    const S p0 = b0[k * ldb], p1 = b0[(k + 1) * ldb];
    const S q0 = b1[k * ldb], q1 = b1[(k + 1) * ldb];
    for (int r = begin; r < end; ++r) {
      const S v0 = x0[r], v1 = x1[r];
      y0[r] -= v0 * p0 + v1 * p1;
      y1[r] -= v0 * q0 + v1 * q1;
    }
  }
  for (; k < kn; ++k) {
    const S* __restrict x0 = x[k];
    const S p0 = b0[k * ldb], q0 = b1[k * ldb];
    for (int r = begin; r < end; ++r) {
      const S v0 = x0[r];
      y0[r] -= v0 * p0;
      y1[r] -= v0 * q0;
    }
  }
}

template <typename S>
void mirrorLowerToUpper(MatrixView<S> A) {
  for (int c = 1; c < A.cols; ++c)
    for (int r = 0; r < c; ++r) A(r, c) = A(c, r);
}

// The exponent field of an IEEE 754 value and the number that carries an
// all-ones exponent into the sign bit: ((bits & kExponent) + kCarry) has the
// sign bit set exactly for an infinity or a NaN.
template <typename S>
struct FloatBits;
template <>
struct FloatBits<float> {
  using U = std::uint32_t;
  static constexpr U kExponent = 0x7f800000u;
  static constexpr U kCarry = 0x00800000u;
  static constexpr U kSign = 0x80000000u;
};
template <>
struct FloatBits<double> {
  using U = std::uint64_t;
  static constexpr U kExponent = 0x7ff0000000000000u;
  static constexpr U kCarry = 0x0010000000000000u;
  static constexpr U kSign = 0x8000000000000000u;
};

template <typename S>
bool allFinite(const S* v, int n) {
  // An integer OR over the bits, without a branch per element, so the
  // compiler vectorises it (measured under callgrind: the per-element
  // std::isfinite with its early exit was 2 % of the engine's instructions
  // per frame, nearly all of it the d x |A| check of X in the update).
  using B = FloatBits<S>;
  using U = typename B::U;
  static_assert(sizeof(U) == sizeof(S), "IEEE 754 binary32 / binary64");
  U any = 0;
  for (int i = 0; i < n; ++i) {
    U u;
    std::memcpy(&u, v + i, sizeof u);
    any |= (u & B::kExponent) + B::kCarry;
  }
  return (any & B::kSign) == 0;
}

#define DIDSLAM_INSTANTIATE(S)                                               \
  template Status choleskyInPlace<S>(MatrixView<S>);                         \
  template void solveLowerInPlace<S>(ConstMatrixView<S>, S*);                \
  template void solveLowerTransposeInPlace<S>(ConstMatrixView<S>, S*);       \
  template void solveRightLowerTransposeInPlace<S>(ConstMatrixView<S>, MatrixView<S>); \
  template void subtractLowerOuterProductPacked<S>(S*, int, ConstMatrixView<S>);    \
  template void subtractCombination<S>(S*, const S*, int, const S*, int, int, int, int); \
  template void subtractCombinationColumns2<S>(S*, S*, const S* const*, const S*, const S*, int, int, int, int); \
  template void subtractCombination2<S>(S*, S*, const S*, int, const S*, const S*, int, int, int, int); \
  template void mirrorLowerToUpper<S>(MatrixView<S>);                        \
  template bool allFinite<S>(const S*, int);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam::dense
