// Private helpers shared by the validators: symmetric access to the lower
// triangle, 2x2 Cholesky, and the incremental extension of a Cholesky factor
// by one pair (two rows), which both HOHCT's level search and JCBB's
// interpretation tree grow their hypotheses with.
#pragma once

#include <didslam/types.hpp>
#include <didslam/validation.hpp>

#include <cmath>
#include <cstdint>

#include "dense.hpp"

namespace didslam::validation::detail {

/// Element (p, q) of a symmetric matrix of which only the lower triangle is
/// stored or trusted.
template <typename S>
inline S lowerSym(ConstMatrixView<S> A, int p, int q) {
  return p >= q ? A(p, q) : A(q, p);
}

/// The factor row block a new pair adds, and the new innovation entries.
template <typename S>
struct PairExtension {
  S c00, c10, c11;  ///< lower 2x2 Cholesky factor of the Schur complement
  S y0, y1;         ///< new entries of C^-1 v (v = g for S, w for L = S^-1)
  S d2_increment;    ///< y0^2 + y1^2: the growth of the quadratic form
};

/// Extend the Cholesky factor C (rows x rows, lower, rows even) of a
/// symmetric positive definite matrix M_KK by one pair j. On entry t0, t1
/// hold the two columns M_{K,j} (length rows); on exit C^-1 M_{K,j}, i.e.
/// the new factor rows. a00, a10, a11 are M_jj; v0, v1 the pair's entries of
/// the vector whose quadratic form is tracked; yPrev = C^-1 v_K. Returns false
/// when the Schur complement M_jj - t^T t is not positive definite
/// (numerically dependent pairs). Cost O(rows^2) — the incremental growth
/// the paper credits JCBB with, used here by both methods.
template <typename S>
inline bool extendByPair(ConstMatrixView<S> C, int rows, S* t0, S* t1, S a00, S a10, S a11,
                         const S* yPrev, S v0, S v1, PairExtension<S>* out) {
  // t <- C^-1 t for both columns at once (forward substitution, inline: at
  // HOHCT's levels rows is 2..6 and a call costs more than the arithmetic).
  for (int l = 0; l < rows; ++l) {
    const S* cl = &C(0, l);
    const S inv = S(1) / cl[l];
    const S x0 = t0[l] * inv, x1 = t1[l] * inv;
    t0[l] = x0;
    t1[l] = x1;
    for (int i = l + 1; i < rows; ++i) {
      t0[i] -= cl[i] * x0;
      t1[i] -= cl[i] * x1;
    }
  }
  S s00 = a00, s10 = a10, s11 = a11, r0 = v0, r1 = v1;
  for (int l = 0; l < rows; ++l) {
    s00 -= t0[l] * t0[l];
    s10 -= t1[l] * t0[l];
    s11 -= t1[l] * t1[l];
    r0 -= t0[l] * yPrev[l];
    r1 -= t1[l] * yPrev[l];
  }
  if (!(s00 > S(0))) return false;
  const S c00 = std::sqrt(s00);
  const S c10 = s10 / c00;
  const S e11 = s11 - c10 * c10;
  if (!(e11 > S(0)) || !std::isfinite(e11)) return false;
  const S c11 = std::sqrt(e11);
  out->c00 = c00;
  out->c10 = c10;
  out->c11 = c11;
  out->y0 = r0 / c00;
  out->y1 = (r1 - c10 * out->y0) / c11;
  out->d2_increment = out->y0 * out->y0 + out->y1 * out->y1;
  return true;
}

/// The growth of D² when pair j joins the pairs K[0..k): C is the factor of
/// S_KK (2k x 2k) and y = C^-1 g_K. Gathers the columns S_{K,j} into t0, t1
/// (2k each; on exit the new factor rows, as extendByPair) and extends by
/// pair j. False when S restricted to K and j is not positive definite.
template <typename S>
inline bool joinPair(ConstMatrixView<S> Sj, const S* g, ConstMatrixView<S> C, const int* K, int k,
                     int j, const S* y, S* t0, S* t1, PairExtension<S>* out) {
  for (int a = 0; a < k; ++a) {
    const int pa = 2 * K[a];
    t0[2 * a] = lowerSym(Sj, pa, 2 * j);
    t0[2 * a + 1] = lowerSym(Sj, pa + 1, 2 * j);
    t1[2 * a] = lowerSym(Sj, pa, 2 * j + 1);
    t1[2 * a + 1] = lowerSym(Sj, pa + 1, 2 * j + 1);
  }
  return extendByPair<S>(C, 2 * k, t0, t1, Sj(2 * j, 2 * j), Sj(2 * j + 1, 2 * j),
                         Sj(2 * j + 1, 2 * j + 1), y, g[2 * j], g[2 * j + 1], out);
}

/// Write the extension into C at rows/cols `rows`, `rows + 1`.
template <typename S>
inline void storeExtension(MatrixView<S> C, int rows, const S* t0, const S* t1,
                           const PairExtension<S>& e) {
  for (int l = 0; l < rows; ++l) {
    C(rows, l) = t0[l];
    C(rows + 1, l) = t1[l];
  }
  C(rows, rows) = e.c00;
  C(rows + 1, rows) = e.c10;
  C(rows + 1, rows + 1) = e.c11;
}

/// v^T M^-1 v for a symmetric 2x2 M = [a00 a10; a10 a11]; false when M is not
/// positive definite.
template <typename S>
inline bool quadForm2(S a00, S a10, S a11, S v0, S v1, S* q) {
  if (!(a00 > S(0))) return false;
  const S c10 = a10 / a00;
  const S e11 = a11 - c10 * a10;
  if (!(e11 > S(0))) return false;
  const S u1 = v1 - c10 * v0;
  *q = v0 * v0 / a00 + u1 * u1 / e11;  // LDL^T of the 2x2 block
  return true;
}

/// Binomial coefficient C(n, k) in integers, exact, saturating at
/// INT64_MAX (so budget checks cannot overflow). Integer, not double: on a
/// single-precision FPU double is software, and this runs every frame.
inline std::int64_t binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  if (k > n - k) k = n - k;
  constexpr std::int64_t kMax = INT64_MAX;
  std::int64_t c = 1;
  for (int i = 0; i < k; ++i) {
    // C(n, i) (n - i) = C(n, i + 1) (i + 1): the division is exact.
    if (c > kMax / (n - i)) return kMax;
    c = c * (n - i) / (i + 1);
  }
  return c;
}

/// HOHCT with the generic leaf sweep at every level: what a build optimised
/// for size runs (hohct.cpp). validateHohct's vectorised sweeps at levels 2
/// and 3 must give the same answer bit for bit; the test compares the two.
template <typename S>
Status validateHohctGenericSweep(const Problem<S>& problem, const ValidationOptions& options,
                                 const S* thresholds, const Workspace<S>& ws,
                                 std::uint8_t* accepted, ValidationResult<S>* result);

}  // namespace didslam::validation::detail
