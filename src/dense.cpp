// Cholesky and triangular solves over column-major views.
#include "dense.hpp"

#include <cmath>

namespace didslam::dense {

template <typename S>
Status choleskyInPlace(MatrixView<S> A) {
  const int n = A.rows;
  // Left-looking by columns: column j (rows j..n-1) receives the axpys
  // -A(j,k) * A(j.., k) of the finished columns k < j, then is scaled by its
  // pivot. Each element sees the same subtractions in the same order k = 0..j-1
  // as the dot-product form, so the result is the same, but the inner loop
  // runs down contiguous columns and vectorises.
  for (int j = 0; j < n; ++j) {
    S* __restrict cj = &A(0, j);  // columns k < j and j never overlap
    for (int k = 0; k < j; ++k) {
      const S* __restrict ck = &A(0, k);
      const S ajk = ck[j];
      for (int i = j; i < n; ++i) cj[i] -= ck[i] * ajk;
    }
    const S d = cj[j];
    if (!(d > S(0)) || !std::isfinite(d)) return Status::kNotPositiveDefinite;
    const S ljj = std::sqrt(d);
    cj[j] = ljj;
    const S inv = S(1) / ljj;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
  }
  return Status::kOk;
}

template <typename S>
void solveLowerInPlace(ConstMatrixView<S> L, S* b) {
  const int n = L.rows;
  for (int j = 0; j < n; ++j) {
    const S bj = b[j] / L(j, j);
    b[j] = bj;
    for (int i = j + 1; i < n; ++i) b[i] -= L(i, j) * bj;
  }
}

template <typename S>
void solveLowerTransposeInPlace(ConstMatrixView<S> L, S* b) {
  const int n = L.rows;
  for (int i = n - 1; i >= 0; --i) {
    S s = b[i];
    for (int k = i + 1; k < n; ++k) s -= L(k, i) * b[k];
    b[i] = s / L(i, i);
  }
}

template <typename S>
void solveRightLowerTransposeInPlace(ConstMatrixView<S> L, MatrixView<S> X) {
  // Y L^T = X  <=>  column j of Y: (X_j - sum_{k<j} Y_k L(j,k)) / L(j,j).
  const int n = L.rows;
  const int rows = X.rows;
  for (int j = 0; j < n; ++j) {
    S* xj = &X(0, j);
    for (int k = 0; k < j; ++k) {
      const S ljk = L(j, k);
      const S* yk = &X(0, k);
      for (int r = 0; r < rows; ++r) xj[r] -= yk[r] * ljk;
    }
    const S inv = S(1) / L(j, j);
    for (int r = 0; r < rows; ++r) xj[r] *= inv;
  }
}

template <typename S>
void mirrorLowerToUpper(MatrixView<S> A) {
  for (int c = 1; c < A.cols; ++c)
    for (int r = 0; r < c; ++r) A(r, c) = A(c, r);
}

template <typename S>
bool allFinite(const S* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

#define DIDSLAM_INSTANTIATE(S)                                               \
  template Status choleskyInPlace<S>(MatrixView<S>);                         \
  template void solveLowerInPlace<S>(ConstMatrixView<S>, S*);                \
  template void solveLowerTransposeInPlace<S>(ConstMatrixView<S>, S*);       \
  template void solveRightLowerTransposeInPlace<S>(ConstMatrixView<S>, MatrixView<S>); \
  template void mirrorLowerToUpper<S>(MatrixView<S>);                        \
  template bool allFinite<S>(const S*, int);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam::dense
