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

/// A <- A - X X^T for the symmetric A (n x n, n = X.rows; X is n x k)
/// stored as its packed lower triangle within `capacity` (packedColumnBase).
/// A and X must not overlap.
template <typename S>
void subtractLowerOuterProductPacked(S* A, int capacity, ConstMatrixView<S> X);

/// subtractCombination for two outputs at once with the same columns of X and
/// two weight rows: y0 -= X b0, y1 -= X b1 on [begin, end). The sums are
/// formed exactly as subtractCombination forms them, so each output is
/// bit-identical to a single call. y0, y1 and X must not overlap.
template <typename S>
void subtractCombination2(S* y0, S* y1, const S* x, int ldx, const S* b0, const S* b1, int ldb,
                          int kn, int begin, int end);

/// subtractCombination2 with the columns given by pointers: column k of X
/// is x[k], read at x[k][r] for r in [begin, end). The same sums in the same
/// order, so each output is bit-identical to subtractCombination over the
/// same values. y0, y1 and the columns must not overlap.
template <typename S>
void subtractCombinationColumns2(S* y0, S* y1, const S* const* x, const S* b0, const S* b1,
                                 int ldb, int kn, int begin, int end);

/// Copy the lower triangle onto the upper one, making A exactly symmetric.
template <typename S>
void mirrorLowerToUpper(MatrixView<S> A);

/// True when every element of the n values is finite.
template <typename S>
bool allFinite(const S* v, int n);

}  // namespace didslam::dense
