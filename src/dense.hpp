// Dense kernels over views: Cholesky and triangular solves (STYLE 11: factor
// once, never invert). Private to the core. They work in place on caller
// storage, so they allocate nothing and put nothing large on the stack, and
// they are not templated on a capacity, so code size does not multiply.
#pragma once

#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam::dense {

/// Factor the symmetric matrix A (n x n, read from its lower triangle) as
/// L L^T, writing L into the lower triangle; the strict upper triangle is not
/// touched. kNotPositiveDefinite when a pivot is not positive and finite —
/// the lower triangle is then partly overwritten, so factor a copy when the
/// original must survive.
template <typename S>
Status choleskyInPlace(MatrixView<S> A);

/// b <- L^-1 b (forward substitution), b of length L.rows.
template <typename S>
void solveLowerInPlace(ConstMatrixView<S> L, S* b);

/// b <- L^-T b (back substitution with the transpose), b of length L.rows.
template <typename S>
void solveLowerTransposeInPlace(ConstMatrixView<S> L, S* b);

/// X <- X L^-T for X with X.cols == L.rows: solves Y L^T = X row by row,
/// column-oriented so it streams through contiguous columns of X.
template <typename S>
void solveRightLowerTransposeInPlace(ConstMatrixView<S> L, MatrixView<S> X);

/// y[r] -= sum_{k < kn} X(r, k) b_k for r in [begin, end), where column k
/// of X starts at x + k ldx and b_k = b[k ldb] (a row of a column-major
/// matrix when ldb is its stride). y must not overlap the kn columns of X.
/// The kernel the updates, solves and factorisations here share.
template <typename S>
void subtractCombination(S* y, const S* x, int ldx, const S* b, int ldb, int kn, int begin,
                         int end);

/// A <- A - X X^T on the lower triangle of A (n x n; X is n x k); the strict upper triangle is not touched. A and X must
/// not overlap.
template <typename S>
void subtractLowerOuterProduct(MatrixView<S> A, ConstMatrixView<S> X);

/// Copy the lower triangle onto the upper one, making A exactly symmetric.
template <typename S>
void mirrorLowerToUpper(MatrixView<S> A);

/// True when every element of the n values is finite.
template <typename S>
bool allFinite(const S* v, int n);

}  // namespace didslam::dense
