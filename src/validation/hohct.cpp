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
// hypothesis costs O(|R|^2) on top of its parent's work.
//
// Only what a level needs is computed: level 0 needs C alone; level 1 the
// 2x2 diagonal blocks of L and w (from C^-1, O(m^3)); level 2 and deeper the
// full L (one more O(m^3) product).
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
using detail::removePair;

// The leaves below one prefix P of a level (P = the first level-1 rejected
// pairs, its factor in rows 0..rows-1 of C, C^-1 w_P in yP and
// w_P^T L_PP^-1 w_P in removedP): for every last pair j >= first,
//     D²_(all but P+j) = D² - removedP - (r_j^T Z_j^-1 r_j),
// Z_j = L_jj - X_j^T X_j and r_j = w_j - X_j^T yP with X_j = C^-1 L_Pj: the
// last step of the downdate, with no factor stored. kRows >= 0 fixes rows at
// compile time (levels 1..3, unrolled; a call costs more than its arithmetic
// there); kRows < 0 takes it at run time. Updates the level's best.
template <int kRows, typename S>
void sweepLeaves(ConstMatrixView<S> L, const S* w, const S* pair_blocks, int m, int rowsRuntime,
                 const int* prefixRows, const S* invDiag, ConstMatrixView<S> C, const S* yP,
                 S d2Full, S removedP, int first, const int* prefix, const Workspace<S>& ws,
                 std::int64_t* leaves, bool* found, S* bestD2) {
  const int rows = kRows >= 0 ? kRows : rowsRuntime;
  S x0[2 * kMaxRejectDepth];
  S x1[2 * kMaxRejectDepth];
  for (int j = first; j < m; ++j) {
    // L_Pj by symmetry from the contiguous columns of the prefix rows.
    for (int l = 0; l < rows; ++l) {
      const S* col = &L(0, prefixRows[l]);
      x0[l] = col[2 * j];
      x1[l] = col[2 * j + 1];
    }
    S s00 = pair_blocks[3 * j], s10 = pair_blocks[3 * j + 1], s11 = pair_blocks[3 * j + 2];
    S r0 = w[2 * j], r1 = w[2 * j + 1];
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

// One level of Algorithm 8 (HOHCT-Rec): all subsets R of `level` pairs, in
// lexicographic order, depth-first over the prefixes of level - 1 pairs; the
// leaves below each prefix are swept by sweepLeaves. Prefix depth d holds
// pair index[d] and rows 2d, 2d+1 of the Cholesky factor of L_PP (in
// ws.depth_factor); depth_d2[d + 1] accumulates w_P^T L_PP^-1 w_P. Writes the
// smallest D²_(all but R) and its R (ws.best_index); returns the leaves.
template <typename S>
std::int64_t searchLevel(ConstMatrixView<S> L, const S* w, const S* pair_blocks, int m, int level,
                         S d2Full, const Workspace<S>& ws, S* bestD2) {
  const int ld = 2 * kMaxRejectDepth;
  const MatrixView<S> C{ws.depth_factor, ld, ld, ld};
  S* t0 = ws.vec_c;
  S* t1 = ws.vec_d;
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
    switch (rows) {
      case 0:
        sweepLeaves<0>(L, w, pair_blocks, m, rows, prefixRows, invDiag, Cc, ws.depth_vec, d2Full,
                       removedP, first, index, ws, &leaves, &found, bestD2);
        break;
      case 2:
        sweepLeaves<2>(L, w, pair_blocks, m, rows, prefixRows, invDiag, Cc, ws.depth_vec, d2Full,
                       removedP, first, index, ws, &leaves, &found, bestD2);
        break;
      case 4:
        sweepLeaves<4>(L, w, pair_blocks, m, rows, prefixRows, invDiag, Cc, ws.depth_vec, d2Full,
                       removedP, first, index, ws, &leaves, &found, bestD2);
        break;
      default:
        sweepLeaves<-1>(L, w, pair_blocks, m, rows, prefixRows, invDiag, Cc, ws.depth_vec, d2Full,
                        removedP, first, index, ws, &leaves, &found, bestD2);
    }
  };
  if (prefixSize == 0) {
    sweep(0);
  } else {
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
      for (int a = 0; a < d; ++a) {  // gather L_{P,j}
        const int pa = 2 * index[a];
        t0[2 * a] = L(pa, 2 * j);
        t0[2 * a + 1] = L(pa + 1, 2 * j);
        t1[2 * a] = L(pa, 2 * j + 1);
        t1[2 * a + 1] = L(pa + 1, 2 * j + 1);
      }
      PairExtension<S> e;
      if (!detail::extendByPair<S>(C, rows, t0, t1, pair_blocks[3 * j], pair_blocks[3 * j + 1],
                                   pair_blocks[3 * j + 2], ws.depth_vec, w[2 * j], w[2 * j + 1],
                                   &e))
        continue;  // L_PP numerically singular: no hypothesis below this one
      detail::storeExtension(C, rows, t0, t1, e);
      ws.depth_vec[rows] = e.y0;
      ws.depth_vec[rows + 1] = e.y1;
      ws.depth_d2[d + 1] = ws.depth_d2[d] + e.d2_increment;
      prefixRows[rows] = 2 * j;
      prefixRows[rows + 1] = 2 * j + 1;
      invDiag[rows] = S(1) / e.c00;
      invDiag[rows + 1] = S(1) / e.c11;
      if (d + 1 == prefixSize) {
        sweep(j + 1);
        continue;
      }
      ++d;
      index[d] = j;
    }
  }
  if (!found) *bestD2 = d2Full;  // every subset was singular: never passes
  return leaves;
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

}  // namespace

template <typename S>
Status validateHohct(const Problem<S>& problem, const ValidationOptions& options,
                     const S* thresholds, const Workspace<S>& ws, std::uint8_t* accepted,
                     ValidationResult<S>* result) {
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

  // Levels 1..r_max (Algorithm 8's reducer loop, "while i < m").
  invertLowerInPlace(A);
  S* w = ws.vec_b;
  levelOneTerms(ConstMatrixView<S>(A), y, w, ws.pair_blocks, m);
  bool haveInformation = false;
  const int lastLevel = options.max_rejected < m - 1 ? options.max_rejected : m - 1;
  int completed = 0;
  bool cut = options.max_rejected < m - 1;
  for (int level = 1; level <= lastLevel; ++level) {
    if (detail::binomial(m, level) > options.hypothesis_budget - result->evaluated) {
      cut = true;
      break;
    }
    if (level >= 2 && !haveInformation) {
      buildInformation(A, ws.vec_c);
      haveInformation = true;
    }
    S best = S(0);
    const std::int64_t leaves =
        searchLevel(ConstMatrixView<S>(A), w, ws.pair_blocks, m, level, d2, ws, &best);
    result->evaluated += leaves;
    result->leaves += leaves;
    completed = level;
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
  if (!haveInformation) buildInformation(A, ws.vec_c);
  int active = m;
  S d2Active = d2;
  if (completed >= 1) {
    // Start from the best hypothesis of the deepest completed level (still
    // in ws.best_index: no later level was started): it is the smallest-D²
    // set of that size, a better start than the full set.
    for (int a = 0; a < completed; ++a) {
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

template Status validateHohct<float>(const Problem<float>&, const ValidationOptions&,
                                     const float*, const Workspace<float>&, std::uint8_t*,
                                     ValidationResult<float>*);
template Status validateHohct<double>(const Problem<double>&, const ValidationOptions&,
                                      const double*, const Workspace<double>&, std::uint8_t*,
                                      ValidationResult<double>*);

}  // namespace didslam::validation
