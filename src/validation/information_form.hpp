// The information form of a factored joint innovation covariance, private
// to HOHCT (SPEC §5): from S = C C^T, A = C^-1 in place; w = S^-1 g and the
// 2x2 diagonal blocks of L = S^-1 (what the level sweeps start from; level 1
// itself is decided by bound, in hohct.cpp); L's lower triangle (levels 2
// and deeper; the greedy fallback mirrors it whole); and the removal of one pair from the
// active set by a Schur complement. Every routine works on views of the
// validator's workspace: no allocation.
#pragma once

#include <cstdint>

#include "dense.hpp"
#include "lanes.hpp"
#include "validation/validation_detail.hpp"

namespace didslam::validation::detail {

// A <- A^-1 for lower-triangular A (n x n), in place, column by column from
// the right. Column j below the diagonal becomes -A22^-1 a21 / a_jj, where
// A22^-1 (columns j+1..) is already final: a triangular matrix-vector
// product, taken eight columns of A22^-1 at a time by
// dense::subtractCombination (one load and store of the output per eight
// terms, vectorised). The strict upper triangle is zeroed first, so that a
// block's own triangle is part of its rectangle (a zero term changes no sum).
// t (n) holds -a21 while the column is rebuilt.
template <typename S>
void invertLowerInPlace(MatrixView<S> A, S* t) {
  const int n = A.rows;
  for (int c = 1; c < n; ++c)
    for (int r = 0; r < c; ++r) A(r, c) = S(0);
  for (int j = n - 1; j >= 0; --j) {
    const S djj = S(1) / A(j, j);
    A(j, j) = djj;
    S* col = &A(0, j);
    for (int k = j + 1; k < n; ++k) {
      t[k] = -col[k];
      col[k] = S(0);
    }
    for (int k0 = j + 1; k0 < n; k0 += 8) {
      const int kb = n - k0 < 8 ? n - k0 : 8;
      dense::subtractCombination(col, &A(0, k0), A.stride, &t[k0], 1, kb, k0, n);
    }
    for (int i = j + 1; i < n; ++i) col[i] *= -djj;
  }
}

// The 2x2 diagonal blocks L_jj of L = S^-1, one array per entry (00, 10,
// 11) so that a sweep over j loads them as vectors.
template <typename S>
struct PairBlocks {
  S* l00;
  S* l10;
  S* l11;
};

// From A = C^-1 (lower): w = C^-T y (= S^-1 g, since y = C^-1 g) and the 2x2
// diagonal blocks of L = S^-1 = C^-T C^-1, L(p, q) = sum_{k >= max(p,q)}
// A(k, p) A(k, q): contiguous column dot products, O(m^2).
template <typename S>
void levelOneTerms(ConstMatrixView<S> A, const S* y, S* w, const PairBlocks<S>& Ljj, int m) {
  const int n = 2 * m;
  for (int p = 0; p < n; ++p) {
    const S* ap = &A(0, p);
    S s = S(0);
    for (int k = p; k < n; ++k) s += ap[k] * y[k];
    w[p] = s;
  }
  for (int j = 0; j < m; ++j) {
    const S* a0 = &A(0, 2 * j);
    const S* a1 = &A(0, 2 * j + 1);
    S s00 = a0[2 * j] * a0[2 * j], s10 = S(0), s11 = S(0);
    for (int k = 2 * j + 1; k < n; ++k) {
      s00 += a0[k] * a0[k];
      s10 += a0[k] * a1[k];
      s11 += a1[k] * a1[k];
    }
    Ljj.l00[j] = s00;
    Ljj.l10[j] = s10;
    Ljj.l11[j] = s11;
  }
}

// A = C^-1 (lower) becomes the lower triangle of L = C^-T C^-1, in place;
// the strict upper triangle is left as it was (HOHCT's level 3 borrows it,
// and the greedy fallback mirrors L whole before it reads it):
// L(i, j) = sum_{k >= i} A(k, i) A(k, j) for i >= j, a dot product of two
// contiguous columns. Columns are done in pairs j, j+1 and rows i upwards,
// two rows at a time: a 2x2 tile of L, four dots sharing their loads of
// columns i, i+1, j, j+1. L(i, j) overwrites A(i, j), which no later entry
// reads (they need rows k > i+1 of columns j, j+1, or columns > j+1).
// Each dot is summed in two partial sums, over even and odd k from its own
// first row, the two lanes of a lanes::Lanes2 (row i+1's lanes are row i's
// swapped), so it is one SIMD multiply-add per two terms and the same bits
// as a scalar sum in that order. n = 2m is even, so the columns pair up
// exactly, and below a column pair rows j+1..n-1 are an odd count: pairs of
// rows, then row n-1 alone.
template <typename S>
void buildInformation(MatrixView<S> A) {
  using lanes::Lanes2;
  using lanes::load2;
  const int n = A.rows;
  for (int j = 0; j + 1 < n; j += 2) {
    const S* a0 = &A(0, j);  // the dot loops only read: no restrict needed
    const S* a1 = &A(0, j + 1);
    S d00 = S(0);  // L(j, j): column j with itself, from row j
    for (int k = j; k < n; ++k) d00 += a0[k] * a0[k];
    A(j, j) = d00;
    int i = j + 1;
    for (; i + 1 < n; i += 2) {
      const S* ai = &A(0, i);
      const S* bi = &A(0, i + 1);
      // Lanes, by the k of a step: row i, {odd, even} from i (its k = i
      // term first); row i+1, {even, odd} from i+1.
      Lanes2<S> p = {S(0), S(0) + ai[i] * a0[i]};  // L(i, j)
      Lanes2<S> q = {S(0), S(0) + ai[i] * a1[i]};  // L(i, j+1)
      Lanes2<S> u = {S(0), S(0)};                  // L(i+1, j)
      Lanes2<S> v = {S(0), S(0)};                  // L(i+1, j+1)
      // i is odd (j even), so k runs over even starts up to n exactly: no
      // odd tail.
      for (int k = i + 1; k + 2 <= n; k += 2) {
        const Lanes2<S> x0 = load2(a0 + k), x1 = load2(a1 + k);
        const Lanes2<S> yi = load2(ai + k), yb = load2(bi + k);
        p += yi * x0;
        q += yi * x1;
        u += yb * x0;
        v += yb * x1;
      }
      A(i, j) = p[1] + p[0];
      A(i, j + 1) = q[1] + q[0];
      A(i + 1, j) = u[0] + u[1];
      A(i + 1, j + 1) = v[0] + v[1];
    }
    // Row n-1: one term per dot (the odd partial sums are empty).
    const S* ai = &A(0, i);
    A(i, j) = (S(0) + ai[i] * a0[i]) + S(0);
    A(i, j + 1) = (S(0) + ai[i] * a1[i]) + S(0);
  }
}

// Remove pair j from the active set of the information form (L, w, D²) by a
// Schur complement: L' = L - L_:J L_JJ^-1 L_J:, w' = w - L_:J L_JJ^-1 w_J,
// D²' = D² - w_J^T L_JJ^-1 w_J — the same identity as the level search, one
// pair at a time. Rows of inactive pairs are updated too (harmless, never
// read) so the inner loop stays branch-free. v0, v1 are n-vectors of scratch.
template <typename S>
bool removePair(MatrixView<S> L, S* w, S* d2, const std::uint8_t* active, int m, int j, S* v0,
                S* v1) {
  const int n = 2 * m;
  const int p0 = 2 * j, p1 = 2 * j + 1;
  const S a00 = L(p0, p0), a10 = L(p1, p0), a11 = L(p1, p1);
  const S det = a00 * a11 - a10 * a10;
  if (!(a00 > S(0)) || !(det > S(0))) return false;
  const S i00 = a11 / det, i10 = -a10 / det, i11 = a00 / det;  // L_JJ^-1
  const S* c0 = &L(0, p0);
  const S* c1 = &L(0, p1);
  for (int p = 0; p < n; ++p) {
    v0[p] = c0[p] * i00 + c1[p] * i10;
    v1[p] = c0[p] * i10 + c1[p] * i11;
  }
  const S wj0 = w[p0], wj1 = w[p1];
  S q = S(0);
  if (!detail::quadForm2(a00, a10, a11, wj0, wj1, &q)) return false;
  *d2 -= q;
  for (int p = 0; p < n; ++p) w[p] -= v0[p] * wj0 + v1[p] * wj1;
  for (int b = 0; b < m; ++b) {
    if (!active[b] || b == j) continue;
    for (int c = 2 * b; c < 2 * b + 2; ++c) {
      const S l0 = L(c, p0), l1 = L(c, p1);
      S* col = &L(0, c);
      for (int p = 0; p < n; ++p) col[p] -= v0[p] * l0 + v1[p] * l1;
    }
  }
  return true;
}

}  // namespace didslam::validation::detail
