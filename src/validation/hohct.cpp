// HOHCT, the Highest Order Hypothesis Compatibility Test (paper Section 3,
// Algorithm 8; SPEC §5).
//
// Level r = 0 tests all m pairs. Level r >= 1 enumerates every hypothesis
// that rejects exactly r pairs — the C(m, r) subsets HOHCT-Rec of Algorithm 8
// builds — and keeps the smallest D²: all hypotheses of a level face the same
// gate chi2(2(m - r), tau), so the smallest passes iff any does, and the
// first level with a passing hypothesis gives the largest jointly compatible
// set (ties by smallest D²), which is what brute-force enumeration returns.
//
// Cost. S is factored once (S = C C^T). With L = S^-1 and w = L g the
// block-inverse identity gives, for a rejected set R,
//     D²_(all but R) = D² - w_R^T (L_RR)^-1 w_R,
// so a hypothesis costs a 2|R| x 2|R| solve instead of a 2m x 2m
// factorisation. The enumeration is depth-first over R in increasing pair
// order and grows the Cholesky factor of L_RR by one pair per depth, so a
// hypothesis costs O(|R|^2) on top of its parent's work. Levels 2 and 3 sweep
// the last pair of their hypotheses across all pairs at once, vectorised
// (sweepLeavesVectorised), and level 3 reuses what its first pair gives every
// leaf (fillPrefixRows01) instead of recomputing it per leaf.
//
// Only what a level needs is computed: level 0 needs C alone; level 1 the
// 2x2 diagonal blocks of L and w, and only for the pairs its bound cannot
// rule out (below); level 2 and deeper L's lower triangle (C^-1 and one
// more O(m^3) product), the strict upper triangle holding what level 3's
// first pairs give their leaves.
//
// Level 1 by bound. Removing pair j lowers D² by q_j = w_j^T (L_jj)^-1 w_j,
// and (L_jj)^-1 = S_jj|rest, the Schur complement of the other pairs in S,
// is at most S_jj; so q_j <= w_j^T S_jj w_j, a bound from S's own diagonal
// block. The pairs are taken by decreasing bound and q_j computed exactly
// (two columns of C^-1, O((2m - 2j)^2)) until the next bound cannot reach
// the best q found: every hypothesis of the level is still decided, so the
// answer is the exhaustive one, and a gross outlier, whose q dwarfs the
// inliers' bounds, usually costs one column pair instead of the O(m^3)
// inverse.
//
// Bounds (beyond the paper). r_max and the hypothesis budget stop the exact
// search; a level is only started when all of its C(m, r) hypotheses fit the
// budget, so the cut is deterministic. Past them HOHCT falls back to greedy
// removal — starting from the best hypothesis of the deepest completed
// level, repeatedly drop the pair whose removal lowers D² most, until the
// remainder is jointly compatible — and flags the result (budget_hit).
#include <didslam/validation.hpp>

#include "dense.hpp"
#include "validation/information_form.hpp"
#include "validation/validation_detail.hpp"

namespace didslam::validation {
namespace {

using detail::PairExtension;
using detail::buildInformation;
using detail::invertLowerInPlace;
using detail::levelOneTerms;
using detail::PairBlocks;
using detail::removePair;

// The leaves below one prefix P of a level (P = the first level-1 rejected
// pairs, its factor in rows 0..rows-1 of C, C^-1 w_P in yP and
// w_P^T L_PP^-1 w_P in removedP): for every last pair j >= first,
//     D²_(all but P+j) = D² - removedP - (r_j^T Z_j^-1 r_j),
// Z_j = L_jj - X_j^T X_j and r_j = w_j - X_j^T yP with X_j = C^-1 L_Pj: the
// last step of the downdate, with no factor stored. Updates the level's
// best. Levels 2 and 3 (rows 2 and 4) take sweepLeavesVectorised instead —
// the same arithmetic in the same order, laid out for the vectoriser — except
// in a build optimised for size, and level 3 with m < 5 (too small to hold
// its first pairs' terms).
template <typename S>
void sweepLeaves(ConstMatrixView<S> L, const S* w0, const S* w1, const PairBlocks<S>& Ljj, int m,
                 int rows,
                 const int* prefixRows, const S* invDiag, ConstMatrixView<S> C, const S* yP,
                 S d2Full, S removedP, int first, const int* prefix, const Workspace<S>& ws,
                 std::int64_t* leaves, bool* found, S* bestD2) {
  S x0[2 * kMaxRejectDepth];
  S x1[2 * kMaxRejectDepth];
  for (int j = first; j < m; ++j) {
    // L_Pj by symmetry from the contiguous columns of the prefix rows.
    for (int l = 0; l < rows; ++l) {
      const S* col = &L(0, prefixRows[l]);
      x0[l] = col[2 * j];
      x1[l] = col[2 * j + 1];
    }
    S s00 = Ljj.l00[j], s10 = Ljj.l10[j], s11 = Ljj.l11[j];
    S r0 = w0[j], r1 = w1[j];
    for (int l = 0; l < rows; ++l) {  // X = C^-1 L_Pj, and the Schur terms on the fly
      S a0 = x0[l], a1 = x1[l];
      for (int k = 0; k < l; ++k) {
        a0 -= C(l, k) * x0[k];
        a1 -= C(l, k) * x1[k];
      }
      a0 *= invDiag[l];
      a1 *= invDiag[l];
      x0[l] = a0;
      x1[l] = a1;
      s00 -= a0 * a0;
      s10 -= a1 * a0;
      s11 -= a1 * a1;
      r0 -= a0 * yP[l];
      r1 -= a1 * yP[l];
    }
    S q = S(0);
    if (!detail::quadForm2(s00, s10, s11, r0, r1, &q)) continue;  // numerically singular
    ++*leaves;
    const S d2 = d2Full - (removedP + q);  // the downdate
    if (!*found || d2 < *bestD2) {
      *found = true;
      *bestD2 = d2;
      for (int a = 0; a < rows / 2; ++a) ws.best_index[a] = prefix[a];
      ws.best_index[rows / 2] = j;
    }
  }
}

// Levels 2 and 3 have their own sweeps, laid out for the vectoriser, except
// in a build optimised for size (-Os: the firmware), which does not
// vectorise: there they would only add code, and the one generic sweep gives
// the same D² bit for bit (detail::validateHohctGenericSweep, tested).
#if defined(__OPTIMIZE_SIZE__)
constexpr bool kVectorisedSweeps = false;
#else
constexpr bool kVectorisedSweeps = true;
#endif

// What the first pair a of a level-3 prefix gives every leaf j >= first
// below it (columns 2a, 2a+1 of L; C's rows 0, 1 are a's factor, yP's
// entries 0, 1 its C^-1 w_a): rows 0 and 1 of X_j = C^-1 L_Pj, x<k>_<l> row l
// of column k, and the Schur terms of Z_j and r_j after those two rows'
// downdates (s00, s10, s11 from L_jj, r0, r1 from w_j), one array each. They
// are the same for every prefix that starts with a, so level 3 computes them
// once per a instead of once per leaf.
template <typename S>
struct PrefixRows01 {
  S* x0_0;
  S* x0_1;
  S* x1_0;
  S* x1_1;
  S* s00;
  S* s10;
  S* s11;
  S* r0;
  S* r1;
};

// One row (u0, u1) of X_j taken out of the Schur terms, as sweepLeaves does
// row by row.
template <typename S>
inline void downdateRow(S u0, S u1, S yl, S* s00, S* s10, S* s11, S* r0, S* r1) {
  *s00 -= u0 * u0;
  *s10 -= u1 * u0;
  *s11 -= u1 * u1;
  *r0 -= u0 * yl;
  *r1 -= u1 * yl;
}

// Rows 0 and 1 of X_j below a first pair (its columns col0, col1 of L, its
// factor's c10 and reciprocal pivots inv0, inv1, its C^-1 w in y0, y1) and
// the Schur terms after their two downdates, from L_jj and w_j: what every
// leaf j below that pair starts from.
template <typename S>
struct FirstPairRows {
  S p0, e0, p1, e1;        ///< rows 0, 1 of X_j's two columns
  S s00, s10, s11, r0, r1;  ///< Z_j and r_j after those rows
};

template <typename S>
inline FirstPairRows<S> firstPairRows(const S* col0, const S* col1, int j, S c10, S inv0, S inv1,
                                      S y0, S y1, S l00, S l10, S l11, S w0, S w1) {
  FirstPairRows<S> f;
  f.p0 = col0[2 * j] * inv0;
  f.e0 = col0[2 * j + 1] * inv0;
  f.p1 = (col1[2 * j] - c10 * f.p0) * inv1;
  f.e1 = (col1[2 * j + 1] - c10 * f.e0) * inv1;
  f.s00 = l00, f.s10 = l10, f.s11 = l11, f.r0 = w0, f.r1 = w1;
  downdateRow(f.p0, f.e0, y0, &f.s00, &f.s10, &f.s11, &f.r0, &f.r1);
  downdateRow(f.p1, f.e1, y1, &f.s00, &f.s10, &f.s11, &f.r0, &f.r1);
  return f;
}

template <typename S>
void fillPrefixRows01(ConstMatrixView<S> L, const S* w0, const S* w1, const PairBlocks<S>& Ljj,
                      const int* prefixRows, const S* invDiag, ConstMatrixView<S> C,
                      const S* yP, int m, int first, const PrefixRows01<S>& X) {
  const S* __restrict col0 = &L(0, prefixRows[0]);
  const S* __restrict col1 = &L(0, prefixRows[1]);
  const S* __restrict l00 = Ljj.l00;
  const S* __restrict l10 = Ljj.l10;
  const S* __restrict l11 = Ljj.l11;
  const S* __restrict wa = w0;
  const S* __restrict wb = w1;
  const S c10 = C(1, 0), inv0 = invDiag[0], inv1 = invDiag[1];
  const S y0 = yP[0], y1 = yP[1];
  S* __restrict x00 = X.x0_0;
  S* __restrict x01 = X.x0_1;
  S* __restrict x10 = X.x1_0;
  S* __restrict x11 = X.x1_1;
  S* __restrict z00 = X.s00;
  S* __restrict z10 = X.s10;
  S* __restrict z11 = X.s11;
  S* __restrict zr0 = X.r0;
  S* __restrict zr1 = X.r1;
  for (int j = first; j < m; ++j) {
    const FirstPairRows<S> f =
        firstPairRows(col0, col1, j, c10, inv0, inv1, y0, y1, l00[j], l10[j], l11[j], wa[j], wb[j]);
    x00[j] = f.p0;
    x10[j] = f.e0;
    x01[j] = f.p1;
    x11[j] = f.e1;
    z00[j] = f.s00;
    z10[j] = f.s10;
    z11[j] = f.s11;
    zr0[j] = f.r0;
    zr1[j] = f.r1;
  }
}

// sweepLeaves for a prefix of one pair (kRows = 2, level 2) or two (kRows =
// 4, level 3, rows 0 and 1 of X_j from fillPrefixRows01): each product, sum
// and quotient is the one sweepLeaves forms, in its order, so the D² are the
// same bit for bit. A branch-free pass over all the leaves gives each its
// D² and one number for the two pivots of Z_j, and the compiler vectorises it
// across the leaves; a scalar pass then drops the numerically singular (a
// pivot not positive, as detail::quadForm2) and keeps the best. Vectorised,
// the leaves share their divisions, which leaf by leaf were most of a leaf's
// latency (each waits for three in a chain). The pair blocks L_jj and w are in
// structure-of-arrays form (levelOneTerms, validateHohct) so the pass loads
// them as vectors.
template <int kRows, typename S>
void sweepLeavesVectorised(ConstMatrixView<S> L, const S* w0, const S* w1,
                           const PairBlocks<S>& Ljj, int m, const int* prefixRows,
                           const S* invDiag, ConstMatrixView<S> C, const S* yP, S d2Full,
                           S removedP, int first, const int* prefix, const PrefixRows01<S>& X,
                           const Workspace<S>& ws, std::int64_t* leaves, bool* found,
                           S* bestD2) {
  static_assert(kRows == 2 || kRows == 4, "levels 2 and 3");
  const S* __restrict colA = &L(0, prefixRows[kRows - 2]);  // the last pair's two columns
  const S* __restrict colB = &L(0, prefixRows[kRows - 1]);
  const S* __restrict l00 = Ljj.l00;
  const S* __restrict l10 = Ljj.l10;
  const S* __restrict l11 = Ljj.l11;
  const S* __restrict wa = w0;  // w by component, one array each
  const S* __restrict wb = w1;
  const S* __restrict x00 = X.x0_0;
  const S* __restrict x01 = X.x0_1;
  const S* __restrict x10 = X.x1_0;
  const S* __restrict x11 = X.x1_1;
  const S* __restrict z00 = X.s00;
  const S* __restrict z10 = X.s10;
  const S* __restrict z11 = X.s11;
  const S* __restrict zr0 = X.r0;
  const S* __restrict zr1 = X.r1;
  // The prefix factor's entries this sweep reads: its last pair's (A, B)
  // reciprocal pivots and C^-1 w entries, and c10 (kRows = 2) or the rows
  // 2, 3 of C (kRows = 4).
  const S c10 = kRows == 2 ? C(1, 0) : S(0);
  const S c20 = kRows == 4 ? C(2, 0) : S(0), c21 = kRows == 4 ? C(2, 1) : S(0);
  const S c30 = kRows == 4 ? C(3, 0) : S(0), c31 = kRows == 4 ? C(3, 1) : S(0);
  const S c32 = kRows == 4 ? C(3, 2) : S(0);
  const S invA = invDiag[kRows - 2], invB = invDiag[kRows - 1];
  const S yA = yP[kRows - 2], yB = yP[kRows - 1];
  constexpr int kChunk = 32;  // one chunk for up to 32 leaves; 512 B of stack in double
  S d2s[kChunk], pivot[kChunk];
  // The level's best so far, kept here (not through the pointers, which the
  // compiler must reload after every store) and written back at the end.
  bool foundHere = *found;
  S best = *bestD2;
  int bestJ = -1;
  std::int64_t computed = 0;
  for (int j0 = first; j0 < m; j0 += kChunk) {
    const int len = m - j0 < kChunk ? m - j0 : kChunk;
    for (int t = 0; t < len; ++t) {
      const int j = j0 + t;
      S s00, s10, s11, r0, r1;  // the Schur terms of Z_j and r_j
      S p0, p1;                 // rows 0, 1 of the first column of X_j
      S e0, e1;                 // ... of the second
      if (kRows == 2) {  // the prefix is the first pair
        const FirstPairRows<S> f = firstPairRows(colA, colB, j, c10, invA, invB, yA, yB, l00[j],
                                                 l10[j], l11[j], wa[j], wb[j]);
        s00 = f.s00, s10 = f.s10, s11 = f.s11, r0 = f.r0, r1 = f.r1;
        p0 = f.p0, e0 = f.e0, p1 = f.p1, e1 = f.e1;
      } else {  // rows 0, 1 and their downdates from the first pair
        s00 = z00[j], s10 = z10[j], s11 = z11[j], r0 = zr0[j], r1 = zr1[j];
        p0 = x00[j];
        e0 = x10[j];
        p1 = x01[j];
        e1 = x11[j];
        // Rows 2 and 3 of X_j by forward substitution: a column pair of L
        // less rows 0 and 1 (weights ck0, ck1 from C), each component alone.
        auto lessRows01 = [&](const S* col, S ck0, S ck1, S* u0, S* u1) {
          *u0 = col[2 * j];
          *u1 = col[2 * j + 1];
          *u0 -= ck0 * p0;
          *u1 -= ck0 * e0;
          *u0 -= ck1 * p1;
          *u1 -= ck1 * e1;
        };
        S a0, a1, b0, b1;
        lessRows01(colA, c20, c21, &a0, &a1);
        a0 *= invA;
        a1 *= invA;
        downdateRow(a0, a1, yA, &s00, &s10, &s11, &r0, &r1);
        lessRows01(colB, c30, c31, &b0, &b1);
        b0 -= c32 * a0;
        b1 -= c32 * a1;
        b0 *= invB;
        b1 *= invB;
        downdateRow(b0, b1, yB, &s00, &s10, &s11, &r0, &r1);
      }
      // detail::quadForm2, without its branches.
      const S c = s10 / s00;
      const S e11 = s11 - c * s10;
      const S u1 = r1 - c * r0;
      const S q = r0 * r0 / s00 + u1 * u1 / e11;
      d2s[t] = d2Full - (removedP + q);  // the downdate
      // One number for both pivots: positive iff both are (a NaN s00 is not).
      pivot[t] = s00 > S(0) ? e11 : s00;
    }
    for (int t = 0; t < len; ++t) {
      if (!(pivot[t] > S(0))) continue;  // numerically singular, as detail::quadForm2
      ++computed;
      if (!foundHere || d2s[t] < best) {
        foundHere = true;
        best = d2s[t];
        bestJ = j0 + t;
      }
    }
  }
  *leaves += computed;
  if (bestJ >= 0) {
    *found = true;
    *bestD2 = best;
    for (int a = 0; a < kRows / 2; ++a) ws.best_index[a] = prefix[a];
    ws.best_index[kRows / 2] = bestJ;
  }
}

// One level of Algorithm 8 (HOHCT-Rec): all subsets R of `level` pairs, in
// lexicographic order, depth-first over the prefixes of level - 1 pairs; the
// leaves below each prefix are swept by sweepLeaves (sweepLeavesVectorised at
// level 2 when kVectorised, and at level 3 when `upper` holds its terms).
// Prefix depth d holds pair index[d] and rows 2d, 2d+1 of the Cholesky
// factor of L_PP (in ws.depth_factor); depth_d2[d + 1] accumulates w_P^T
// L_PP^-1 w_P. w is read by component (w0, w1). Writes the smallest
// D²_(all but R) and its R (ws.best_index); returns the leaves. Levels 2 and
// deeper only (level >= 2: a prefix of at least one pair); level 1 goes by
// bound (boundedLevelOne).
template <bool kVectorised, typename S>
std::int64_t searchLevel(ConstMatrixView<S> L, const S* w0, const S* w1, const PairBlocks<S>& Ljj,
                         int m, int level, S d2Full, S* upper, const Workspace<S>& ws,
                         S* bestD2) {
  const int ld = 2 * kMaxRejectDepth;
  const MatrixView<S> C{ws.depth_factor, ld, ld, ld};
  S t0[2 * kMaxRejectDepth];
  S t1[2 * kMaxRejectDepth];
  // What level 3's first pair gives its leaves: rows 0, 1 of X_j in vec_c
  // and vec_d (free during the level search), the Schur terms in five
  // arrays of `upper`, L's strict upper triangle (validateHohct; null when m
  // is too small to hold them: then the generic sweep).
  const int n = 2 * m;
  const bool level3Vectorised = kVectorised && upper != nullptr;
  const PrefixRows01<S> X{ws.vec_c,
                          ws.vec_c + ws.capacity,
                          ws.vec_d,
                          ws.vec_d + ws.capacity,
                          upper,
                          upper == nullptr ? nullptr : upper + n,
                          upper == nullptr ? nullptr : upper + 2 * n,
                          upper == nullptr ? nullptr : upper + 3 * n,
                          upper == nullptr ? nullptr : upper + 4 * n};
  int* index = ws.index;
  int prefixRows[2 * kMaxRejectDepth];
  S invDiag[2 * kMaxRejectDepth];
  std::int64_t leaves = 0;
  bool found = false;
  ws.depth_d2[0] = S(0);
  const int prefixSize = level - 1;
  auto sweep = [&](int first) {
    const int rows = 2 * prefixSize;
    const ConstMatrixView<S> Cc(C);
    const S removedP = ws.depth_d2[prefixSize];
    if constexpr (kVectorised) {
      if (rows == 2) {
        sweepLeavesVectorised<2>(L, w0, w1, Ljj, m, prefixRows, invDiag, Cc, ws.depth_vec,
                                 d2Full, removedP, first, index, X, ws, &leaves, &found, bestD2);
        return;
      }
      if (rows == 4 && level3Vectorised) {
        sweepLeavesVectorised<4>(L, w0, w1, Ljj, m, prefixRows, invDiag, Cc, ws.depth_vec,
                                 d2Full, removedP, first, index, X, ws, &leaves, &found, bestD2);
        return;
      }
    }
    sweepLeaves(L, w0, w1, Ljj, m, rows, prefixRows, invDiag, Cc, ws.depth_vec, d2Full, removedP,
                first, index, ws, &leaves, &found, bestD2);
  };
  int d = 0;
  index[0] = -1;
  while (true) {
    const int j = ++index[d];
    if (j > m - level + d) {  // no room left for the deeper pairs
      if (d == 0) break;
      --d;
      continue;
    }
    const int rows = 2 * d;
    for (int a = 0; a < d; ++a) {  // gather L_{P,j} = L_{j,P}^T, L's lower triangle
      const int pa = 2 * index[a];
      t0[2 * a] = L(2 * j, pa);
      t0[2 * a + 1] = L(2 * j, pa + 1);
      t1[2 * a] = L(2 * j + 1, pa);
      t1[2 * a + 1] = L(2 * j + 1, pa + 1);
    }
    PairExtension<S> e;
    if (!detail::extendByPair<S>(C, rows, t0, t1, Ljj.l00[j], Ljj.l10[j], Ljj.l11[j],
                                 ws.depth_vec, w0[j], w1[j], &e))
      continue;  // L_PP numerically singular: no hypothesis below this one
    detail::storeExtension(C, rows, t0, t1, e);
    ws.depth_vec[rows] = e.y0;
    ws.depth_vec[rows + 1] = e.y1;
    ws.depth_d2[d + 1] = ws.depth_d2[d] + e.d2_increment;
    prefixRows[rows] = 2 * j;
    prefixRows[rows + 1] = 2 * j + 1;
    invDiag[rows] = S(1) / e.c00;
    invDiag[rows + 1] = S(1) / e.c11;
    if (level3Vectorised && level == 3 && d == 0)
      fillPrefixRows01(L, w0, w1, Ljj, prefixRows, invDiag, ConstMatrixView<S>(C), ws.depth_vec,
                       m, j + 1, X);
    if (d + 1 == prefixSize) {
      sweep(j + 1);
      continue;
    }
    ++d;
    index[d] = j;
  }
  if (!found) *bestD2 = d2Full;  // every subset was singular: never passes
  return leaves;
}

// Level 1 by bound (see the top of the file). C holds the factor of S (lower
// triangle), y = C^-1 g; writes w = S^-1 g into w. Decides every hypothesis
// of the level, computing q_j exactly only where the bound q_j <= w_j^T S_jj
// w_j could still beat the best; writes the smallest D²_(all but j) (d2Full
// when every L_jj is numerically singular, so it never passes) and its j
// (ws.best_index[0]); returns the hypotheses computed exactly. Ties go to the
// smaller j, as the exhaustive sweep in pair order gives them. Scratch:
// vec_c, vec_d (two columns of C^-1), pair_blocks (the bounds), stage.
template <typename S>
std::int64_t boundedLevelOne(ConstMatrixView<S> Sj, ConstMatrixView<S> C, const S* y, S* w, int m,
                             S d2Full, const Workspace<S>& ws, S* bestD2) {
  const int n = 2 * m;
  for (int p = 0; p < n; ++p) w[p] = y[p];
  dense::solveLowerTransposeInPlace(C, w);
  // The bounds, widened by a relative margin for the rounding of the exact
  // q_j (from a factor of S, in float for the engine). The margin is not tied
  // to S's condition: on an ill-conditioned S a hypothesis whose computed q_j
  // rounds above its bound by more could be missed, which is a near-tie within
  // rounding of the exhaustive answer, not a different level.
  constexpr S kMargin = S(1) + S(1) / S(256);
  S* bound = ws.pair_blocks;
  for (int j = 0; j < m; ++j) {
    const S w0 = w[2 * j], w1 = w[2 * j + 1];
    const S b = Sj(2 * j, 2 * j) * w0 * w0 + S(2) * Sj(2 * j + 1, 2 * j) * w0 * w1 +
                Sj(2 * j + 1, 2 * j + 1) * w1 * w1;
    bound[j] = b * kMargin;
    ws.stage[j] = 0;
  }
  S* a0 = ws.vec_c;
  S* a1 = ws.vec_d;
  std::int64_t exact = 0;
  bool found = false;
  int bestJ = -1;
  *bestD2 = d2Full;
  while (true) {
    int j = -1;
    for (int k = 0; k < m; ++k)
      if (!ws.stage[k] && (j < 0 || bound[k] > bound[j])) j = k;
    if (j < 0) break;
    // D²_(all but k) >= d2Full - bound[k] for every k left: none can win.
    if (found && d2Full - bound[j] > *bestD2) break;
    ws.stage[j] = 1;
    // Columns 2j, 2j+1 of C^-1 (zero above row 2j): forward substitution
    // with C's trailing block from row 2j, then the 2x2 block
    // L_jj = (C^-1)^T C^-1 over those rows.
    const int p = 2 * j;
    for (int i = p; i < n; ++i) a0[i] = a1[i] = S(0);
    a0[p] = S(1);
    a1[p + 1] = S(1);
    const ConstMatrixView<S> trailing(&C(p, p), n - p, n - p, C.stride);
    dense::solveLowerInPlace(trailing, a0 + p);
    dense::solveLowerInPlace(trailing, a1 + p);
    S l00 = S(0), l10 = S(0), l11 = S(0);
    for (int i = p; i < n; ++i) {
      l00 += a0[i] * a0[i];
      l10 += a0[i] * a1[i];
      l11 += a1[i] * a1[i];
    }
    S q = S(0);
    if (!detail::quadForm2(l00, l10, l11, w[p], w[p + 1], &q)) continue;  // numerically singular
    ++exact;
    const S d2 = d2Full - q;
    if (!found || d2 < *bestD2 || (d2 == *bestD2 && j < bestJ)) {
      found = true;
      *bestD2 = d2;
      bestJ = j;
    }
  }
  if (found) ws.best_index[0] = bestJ;
  return exact;
}

template <typename S>
void copyLower(ConstMatrixView<S> src, MatrixView<S> dst) {
  for (int c = 0; c < dst.cols; ++c)
    for (int r = c; r < dst.rows; ++r) dst(r, c) = src(r, c);
}

template <typename S>
void finish(ValidationResult<S>* result, int m, int accepted, S d2, const S* thresholds) {
  result->r = m - accepted;
  result->d2 = d2;
  result->threshold = thresholds[2 * accepted];
}

// The whole test (validateHohct), with the vectorised sweeps at levels 2 and
// 3 or with the generic sweep at every level.
template <bool kVectorised, typename S>
Status hohct(const Problem<S>& problem, const ValidationOptions& options, const S* thresholds,
             const Workspace<S>& ws, std::uint8_t* accepted, ValidationResult<S>* result) {
  const Status checked = checkProblem(problem, ws.capacity);
  if (!ok(checked)) return checked;
  if (options.max_rejected < 0 || options.max_rejected > kMaxRejectDepth ||
      options.hypothesis_budget < 1)
    return Status::kInvalidArgument;
  const int m = problem.m;
  const int n = 2 * m;
  *result = ValidationResult<S>{};
  result->method = ValidationMethod::kHohct;
  result->m = m;
  for (int j = 0; j < m; ++j) accepted[j] = 1;
  if (m == 0) {
    finish(result, 0, 0, S(0), thresholds);
    return Status::kOk;
  }

  // Level 0: factor S once and test the optimistic hypothesis (Eq. 15).
  const MatrixView<S> A{ws.matrix, n, n, n};
  copyLower(problem.S_joint, A);
  if (!ok(dense::choleskyInPlace(A))) return Status::kNotPositiveDefinite;
  S* y = ws.vec_a;
  for (int p = 0; p < n; ++p) y[p] = problem.g[p];
  dense::solveLowerInPlace(ConstMatrixView<S>(A), y);
  S d2 = S(0);
  for (int p = 0; p < n; ++p) d2 += y[p] * y[p];
  result->evaluated = 1;
  if (d2 <= thresholds[n]) {
    finish(result, m, m, d2, thresholds);
    return Status::kOk;
  }

  // Levels 1..r_max (Algorithm 8's reducer loop, "while i < m"). Level 1
  // first by bound, on the factor alone.
  S* w = ws.vec_b;
  const int lastLevel = options.max_rejected < m - 1 ? options.max_rejected : m - 1;
  int completed = 0;
  int bestLevel = 0;  // the deepest level whose best is in ws.best_index
  bool cut = options.max_rejected < m - 1;
  if (lastLevel >= 1 && detail::binomial(m, 1) > options.hypothesis_budget - result->evaluated) {
    cut = true;  // not even level 1 fits the budget
  } else if (lastLevel >= 1) {
    S best = S(0);
    const std::int64_t exact = boundedLevelOne(problem.S_joint, ConstMatrixView<S>(A), y, w, m,
                                               d2, ws, &best);
    result->leaves += exact;
    result->evaluated += m;  // every hypothesis of the level decided
    completed = 1;
    if (exact > 0) bestLevel = 1;
    if (best <= thresholds[2 * (m - 1)]) {
      accepted[ws.best_index[0]] = 0;
      finish(result, m, m - 1, best, thresholds);
      return Status::kOk;
    }
  }
  invertLowerInPlace(A, ws.vec_c);
  const PairBlocks<S> Ljj{ws.pair_blocks, ws.pair_blocks + ws.capacity,
                          ws.pair_blocks + 2 * ws.capacity};
  levelOneTerms(ConstMatrixView<S>(A), y, w, Ljj, m);
  // y is not read again: vec_a takes w by component for the level sweeps.
  for (int j = 0; j < m; ++j) {
    ws.vec_a[j] = w[2 * j];
    ws.vec_a[ws.capacity + j] = w[2 * j + 1];
  }
  bool haveInformation = false;
  for (int level = 2; level <= lastLevel && completed == level - 1; ++level) {
    if (detail::binomial(m, level) > options.hypothesis_budget - result->evaluated) {
      cut = true;
      break;
    }
    if (!haveInformation) {
      buildInformation(A);
      haveInformation = true;
    }
    S best = S(0);
    // Level 3's per-first-pair terms in L's strict upper triangle, rows
    // 0..m-1 of columns m..m+4 (buildInformation writes the lower only).
    S* upper = level == 3 && m >= 5 ? &A(0, m) : nullptr;
    const std::int64_t leaves =
        searchLevel<kVectorised>(ConstMatrixView<S>(A), ws.vec_a, ws.vec_a + ws.capacity,
                                 Ljj, m, level, d2, upper, ws, &best);
    result->evaluated += leaves;
    result->leaves += leaves;
    completed = level;
    if (leaves > 0) bestLevel = level;
    if (best <= thresholds[2 * (m - level)]) {
      for (int a = 0; a < level; ++a) accepted[ws.best_index[a]] = 0;
      finish(result, m, m - level, best, thresholds);
      return Status::kOk;
    }
  }
  if (!cut) {
    // Every level up to m - 1 failed: only the empty hypothesis is left, and
    // it is compatible by definition (Algorithm 8 ends its loop at i = m).
    for (int j = 0; j < m; ++j) accepted[j] = 0;
    finish(result, m, 0, S(0), thresholds);
    return Status::kOk;
  }

  // Greedy fallback (flagged), on the information form.
  result->budget_hit = true;
  if (!haveInformation) buildInformation(A);
  dense::mirrorLowerToUpper(A);  // removePair reads and updates the whole of L
  int active = m;
  S d2Active = d2;
  if (bestLevel >= 1) {
    // Start from the best hypothesis of the deepest completed level that had
    // one (still in ws.best_index: no later level wrote it): it is the
    // smallest-D² set of that size, a better start than the full set. A level
    // whose every hypothesis was numerically singular leaves none.
    for (int a = 0; a < bestLevel; ++a) {
      const int j = ws.best_index[a];
      if (!removePair(A, w, &d2Active, accepted, m, j, ws.vec_c, ws.vec_d))
        return Status::kNotPositiveDefinite;
      accepted[j] = 0;
      --active;
    }
  }
  while (active > 0 && d2Active > thresholds[2 * active]) {
    int bestPair = -1;
    S bestDrop = S(0);
    for (int j = 0; j < m; ++j) {
      if (!accepted[j]) continue;
      S drop = S(0);
      ++result->evaluated;
      if (!detail::quadForm2(A(2 * j, 2 * j), A(2 * j + 1, 2 * j), A(2 * j + 1, 2 * j + 1),
                             w[2 * j], w[2 * j + 1], &drop))
        continue;
      if (bestPair < 0 || drop > bestDrop) {
        bestPair = j;
        bestDrop = drop;
      }
    }
    if (bestPair < 0) return Status::kNotPositiveDefinite;
    if (!removePair(A, w, &d2Active, accepted, m, bestPair, ws.vec_c, ws.vec_d))
      return Status::kNotPositiveDefinite;
    accepted[bestPair] = 0;
    --active;
  }
  if (active == 0) d2Active = S(0);
  finish(result, m, active, d2Active, thresholds);
  return Status::kOk;
}

}  // namespace

template <typename S>
Status validateHohct(const Problem<S>& problem, const ValidationOptions& options,
                     const S* thresholds, const Workspace<S>& ws, std::uint8_t* accepted,
                     ValidationResult<S>* result) {
  return hohct<kVectorisedSweeps>(problem, options, thresholds, ws, accepted, result);
}

namespace detail {
template <typename S>
Status validateHohctGenericSweep(const Problem<S>& problem, const ValidationOptions& options,
                                 const S* thresholds, const Workspace<S>& ws,
                                 std::uint8_t* accepted, ValidationResult<S>* result) {
  return hohct<false>(problem, options, thresholds, ws, accepted, result);
}
template Status validateHohctGenericSweep<float>(const Problem<float>&, const ValidationOptions&,
                                                 const float*, const Workspace<float>&,
                                                 std::uint8_t*, ValidationResult<float>*);
template Status validateHohctGenericSweep<double>(const Problem<double>&,
                                                  const ValidationOptions&, const double*,
                                                  const Workspace<double>&, std::uint8_t*,
                                                  ValidationResult<double>*);
}  // namespace detail

template Status validateHohct<float>(const Problem<float>&, const ValidationOptions&,
                                     const float*, const Workspace<float>&, std::uint8_t*,
                                     ValidationResult<float>*);
template Status validateHohct<double>(const Problem<double>&, const ValidationOptions&,
                                      const double*, const Workspace<double>&, std::uint8_t*,
                                      ValidationResult<double>*);

}  // namespace didslam::validation
