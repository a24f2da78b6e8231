// The direct joint Mahalanobis distance of a subset (Eq. 15) and the input
// checks every validator starts with.
#include <didslam/validation.hpp>

#include "dense.hpp"
#include "validation/validation_detail.hpp"

namespace didslam::validation {

template <typename S>
Status checkProblem(const Problem<S>& problem, int capacity) {
  const int m = problem.m;
  if (m < 0) return Status::kInvalidArgument;
  if (m > capacity) return Status::kCapacityExceeded;
  if (m == 0) return Status::kOk;
  const ConstMatrixView<S>& A = problem.S_joint;
  if (problem.g == nullptr || A.data == nullptr || A.rows != 2 * m || A.cols != 2 * m ||
      A.stride < A.rows)
    return Status::kInvalidArgument;
  if (!dense::allFinite(problem.g, 2 * m)) return Status::kNonFinite;
  for (int c = 0; c < A.cols; ++c)
    if (!dense::allFinite(&A(c, c), A.rows - c)) return Status::kNonFinite;
  return Status::kOk;
}

template <typename S>
Status subsetD2(const Problem<S>& problem, const std::uint8_t* mask, const Workspace<S>& ws,
                S* d2) {
  const int m = problem.m;
  int* idx = ws.index;
  int k = 0;
  for (int j = 0; j < m; ++j)
    if (mask[j]) idx[k++] = j;
  *d2 = S(0);
  if (k == 0) return Status::kOk;
  const int n = 2 * k;
  const MatrixView<S> A{ws.matrix, n, n, n};
  S* y = ws.vec_a;
  for (int b = 0; b < k; ++b) {
    for (int c = 0; c < 2; ++c) {
      const int col = 2 * idx[b] + c;
      y[2 * b + c] = problem.g[col];
      for (int a = b; a < k; ++a)
        for (int r = (a == b ? c : 0); r < 2; ++r)
          A(2 * a + r, 2 * b + c) = detail::lowerSym(problem.S_joint, 2 * idx[a] + r, col);
    }
  }
  if (!ok(dense::choleskyInPlace(A))) return Status::kNotPositiveDefinite;
  dense::solveLowerInPlace(ConstMatrixView<S>(A), y);
  S s = S(0);
  for (int p = 0; p < n; ++p) s += y[p] * y[p];
  *d2 = s;
  return Status::kOk;
}

template Status checkProblem<float>(const Problem<float>&, int);
template Status checkProblem<double>(const Problem<double>&, int);
template Status subsetD2<float>(const Problem<float>&, const std::uint8_t*,
                                const Workspace<float>&, float*);
template Status subsetD2<double>(const Problem<double>&, const std::uint8_t*,
                                 const Workspace<double>&, double*);

}  // namespace didslam::validation
