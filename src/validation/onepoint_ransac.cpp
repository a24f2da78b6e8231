// 1-point RANSAC (Civera, Grasa, Davison & Montiel, "1-Point RANSAC for EKF
// Filtering", J. Field Robotics 2010), beside HOHCT and JCBB on the same
// inputs (SPEC §5), in the linearised form the joint innovation allows.
//
// The paper's input is z_IC, the matches inside their individual gates, so
// the candidates here are the individually compatible pairs
// (g_j^T S_jj^-1 g_j <= chi2(2, tau)); the others can only be rescued.
//
// Hypotheses, from one pair each. The EKF update with pair i alone has gain
// K_i = P H_i^T S_ii^-1 and moves the prediction of pair j by
// H_j K_i g_i = S_ji S_ii^-1 g_i: R is block-diagonal, so the off-diagonal
// block S_ji = H_j P H_i^T. Pair j's residual under hypothesis i is then
//     e_j|i = g_j - S_ji S_ii^-1 g_i,
// and j supports i when |e_j|i| <= one_point_threshold_px. Pair i supports
// itself: its own residual, R_i S_ii^-1 g_i, needs R_i, which S does not
// separate out, and is small whenever the prediction's uncertainty dominates
// R, the case 1-point RANSAC is built for. The best hypothesis has the most
// supporters, ties by the smaller sum of their squared residuals, then by the
// smaller individual D² of pair i.
//
// Count. Hypotheses are candidates drawn without replacement (a partial
// Fisher–Yates shuffle driven by a small generator seeded afresh on every
// call, so the answer is a function of the problem and the options). After
// each new best the count needed is the paper's
//     n_hyp = log(1 - p) / log(1 - epsilon),
// epsilon = best support / candidates (the support counts candidates only);
// it never exceeds the candidates, and one_point_max_hypotheses caps it
// (budget_hit when the cap stops the search early).
//
// Rescue of the high-innovation inliers, linearised. The supporters A of the
// best hypothesis, the low-innovation inliers, are accepted. Every other pair
// j is tested conditioned on them:
//     g_j|A = g_j - S_jA S_AA^-1 g_A,   S_j|A = S_jj - S_jA S_AA^-1 S_Aj,
// accepted when g_j|A^T S_j|A^-1 g_j|A <= chi2(2, tau). S_AA = C C^T is
// factored once; with y = C^-1 g_A and t = C^-1 S_Aj both terms are inner
// products, and the distance is exactly the growth of D² when pair j joins A
// — detail::joinPair, which JCBB grows its branches with (STYLE 11: no
// inverse).
//
// Each rescued pair is tested alone against A, not with the other rescued
// pairs, so (as in the paper) the accepted set is not guaranteed jointly
// compatible; the reported D² is that of the accepted set, as for
// individual compatibility, so a replay can hold it against chi2(2 (m - r)).
// Cost: O(m) per hypothesis, O(|A|^3 + m |A|^2) for the rescue.
//
// The gate one_point_threshold_px (default 3 px = 3 sigma_px), measured on 3000
// generated problems (m = 2..20, tests/validation/test_onepoint_ransac.cpp):
//   gate               0.5 px  1 px   2 px   3 px   5 px   10 px
//   outliers accepted  1.94 %  1.76   1.56   1.48   1.75   3.16  (HOHCT 2.56)
//   inliers kept       92.1 %  92.1   91.8   92.6   95.6   98.0  (HOHCT 99.4)
//   hypotheses         8.5     8.2    6.2    4.4    2.6    1.3
// Past ~5 px outliers get into A untested; 3 px admits the fewest outliers.
#include <didslam/validation.hpp>

#include <cmath>

#include "dense.hpp"
#include "validation/validation_detail.hpp"

namespace didslam::validation {
namespace {

// SplitMix64 spreads the seed over the state, xorshift64* draws (Vigna,
// "An experimental exploration of Marsaglia's xorshift generators", 2016):
// one word of state, the same sequence on every platform.
class HypothesisRng {
 public:
  explicit HypothesisRng(std::uint64_t seed) {
    std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    state_ = z != 0 ? z : 1;  // xorshift's state must not be zero
  }
  // Uniform in [0, n) for n >= 1: the top 32 bits scaled by n, no modulo.
  int below(int n) {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    const std::uint64_t x = state_ * 0x2545f4914f6cdd1dULL;
    return static_cast<int>(((x >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }

 private:
  std::uint64_t state_ = 1;
};

// Hypotheses needed for probability p of at least one drawn from an inlier,
// given `support` of `candidates` (support >= 1): the paper's n_hyp.
int adaptiveCount(float p, int support, int candidates) {
  if (support >= candidates) return 1;
  if (!(p < 1.0f)) return candidates;  // p = 1: every candidate
  const float epsilon = float(support) / float(candidates);
  const float n = std::ceil(std::log(1.0f - p) / std::log(1.0f - epsilon));
  return n < float(candidates) ? static_cast<int>(n) : candidates;
}

constexpr std::uint8_t kCandidate = 1;  // individually compatible
constexpr std::uint8_t kLowInnovation = 2;  // a supporter of the best hypothesis

template <typename S>
struct Support {
  int count = 0;
  S spread = S(0);  // sum of the supporters' squared residuals, px²
  S own = S(0);     // g_i^T S_ii^-1 g_i of the hypothesis pair itself
};

// The better hypothesis: more supporters, then the smaller spread, then the
// more compatible pair itself — an order that does not depend on the draws
// (with one supporter each, the spread is 0 for all).
template <typename S>
bool better(const Support<S>& a, const Support<S>& b) {
  if (a.count != b.count) return a.count > b.count;
  if (a.spread != b.spread) return a.spread < b.spread;
  return a.own < b.own;
}

// Supporters of the hypothesis of pair i among the candidates; with `mark`
// they also get the kLowInnovation flag in `flags`.
template <typename S>
Support<S> supportOf(const Problem<S>& problem, const S* factors, std::uint8_t* flags, int i,
                     S threshold2, bool mark) {
  const ConstMatrixView<S> Sj = problem.S_joint;
  const S* g = problem.g;
  // a = S_ii^-1 g_i by the pair's 2x2 Cholesky factor.
  const S c00 = factors[3 * i], c10 = factors[3 * i + 1], c11 = factors[3 * i + 2];
  const S u0 = g[2 * i] / c00;
  const S u1 = (g[2 * i + 1] - c10 * u0) / c11;
  const S a1 = u1 / c11;
  const S a0 = (u0 - c10 * a1) / c00;
  Support<S> s;
  s.own = u0 * u0 + u1 * u1;
  for (int j = 0; j < problem.m; ++j) {
    if (!(flags[j] & kCandidate)) continue;
    S e2 = S(0);
    if (j != i) {
      // e_j|i = g_j - S_ji a: the prediction moved by the partial update.
      const S e0 = g[2 * j] - detail::lowerSym(Sj, 2 * j, 2 * i) * a0 -
                   detail::lowerSym(Sj, 2 * j, 2 * i + 1) * a1;
      const S e1 = g[2 * j + 1] - detail::lowerSym(Sj, 2 * j + 1, 2 * i) * a0 -
                   detail::lowerSym(Sj, 2 * j + 1, 2 * i + 1) * a1;
      e2 = e0 * e0 + e1 * e1;
      if (!(e2 <= threshold2)) continue;
    }
    ++s.count;
    s.spread += e2;
    if (mark) flags[j] |= kLowInnovation;
  }
  return s;
}

}  // namespace

template <typename S>
Status validateOnePointRansac(const Problem<S>& problem, const ValidationOptions& options,
                              const S* thresholds, const Workspace<S>& ws,
                              std::uint8_t* accepted, ValidationResult<S>* result) {
  const Status checked = checkProblem(problem, ws.capacity);
  if (!ok(checked)) return checked;
  if (!(options.one_point_threshold_px > 0.0f) || !std::isfinite(options.one_point_threshold_px) ||
      !(options.one_point_success > 0.0f) || !(options.one_point_success <= 1.0f) ||
      options.one_point_max_hypotheses < 1)
    return Status::kInvalidArgument;
  const int m = problem.m;
  const ConstMatrixView<S> Sj = problem.S_joint;
  const S* g = problem.g;
  *result = ValidationResult<S>{};
  result->method = ValidationMethod::kOnePointRansac;
  result->m = m;
  result->threshold = thresholds[2];

  // Individual gates: factor every S_jj once (kept for the hypotheses).
  S* factors = ws.pair_blocks;
  std::uint8_t* flags = ws.stage;
  int* candidates = ws.index;
  int nCandidates = 0;
  for (int j = 0; j < m; ++j) {
    const S a00 = Sj(2 * j, 2 * j), a10 = Sj(2 * j + 1, 2 * j), a11 = Sj(2 * j + 1, 2 * j + 1);
    if (!(a00 > S(0))) return Status::kNotPositiveDefinite;
    const S c00 = std::sqrt(a00);
    const S c10 = a10 / c00;
    const S e11 = a11 - c10 * c10;
    if (!(e11 > S(0)) || !std::isfinite(e11)) return Status::kNotPositiveDefinite;
    const S c11 = std::sqrt(e11);
    factors[3 * j] = c00;
    factors[3 * j + 1] = c10;
    factors[3 * j + 2] = c11;
    const S u0 = g[2 * j] / c00;
    const S u1 = (g[2 * j + 1] - c10 * u0) / c11;
    flags[j] = 0;
    if (u0 * u0 + u1 * u1 <= thresholds[2]) {
      flags[j] = kCandidate;
      candidates[nCandidates++] = j;
    }
  }

  // Hypotheses, drawn without replacement until the adaptive count or the cap.
  const S threshold2 =
      static_cast<S>(options.one_point_threshold_px) * static_cast<S>(options.one_point_threshold_px);
  HypothesisRng rng(options.one_point_seed);
  int best = -1;
  Support<S> bestSupport;
  int needed = nCandidates;  // epsilon unknown: at most every candidate
  int drawn = 0;
  bool budget_hit = false;
  while (drawn < needed) {
    if (drawn >= options.one_point_max_hypotheses) {
      budget_hit = true;
      break;
    }
    const int k = drawn + rng.below(nCandidates - drawn);
    const int i = candidates[k];
    candidates[k] = candidates[drawn];
    candidates[drawn] = i;
    ++drawn;
    const Support<S> s = supportOf(problem, factors, flags, i, threshold2, false);
    if (best < 0 || better(s, bestSupport)) {
      if (s.count > bestSupport.count)
        needed = adaptiveCount(options.one_point_success, s.count, nCandidates);
      best = i;
      bestSupport = s;
    }
  }

  // The low-innovation inliers A, in pair order.
  int* A = ws.best_index;
  int nA = 0;
  if (best >= 0) (void)supportOf(problem, factors, flags, best, threshold2, true);
  for (int j = 0; j < m; ++j)
    if (flags[j] & kLowInnovation) A[nA++] = j;

  // Rescue: factor S_AA once, then test every other pair conditioned on A.
  const int rows = 2 * nA;
  const MatrixView<S> C{ws.matrix, rows, rows, rows > 0 ? rows : 1};
  S* y = ws.vec_a;  // C^-1 g_A
  for (int b = 0; b < nA; ++b) {
    for (int c = 0; c < 2; ++c) {
      const int col = 2 * A[b] + c;
      y[2 * b + c] = g[col];
      for (int a = b; a < nA; ++a)
        for (int r = (a == b ? c : 0); r < 2; ++r)
          C(2 * a + r, 2 * b + c) = detail::lowerSym(Sj, 2 * A[a] + r, col);
    }
  }
  if (nA > 0) {
    if (!ok(dense::choleskyInPlace(C))) return Status::kNotPositiveDefinite;
    dense::solveLowerInPlace(ConstMatrixView<S>(C), y);
  }
  S* t0 = ws.vec_c;
  S* t1 = ws.vec_d;
  int kept = 0;
  for (int j = 0; j < m; ++j) {
    if (flags[j] & kLowInnovation) {
      accepted[j] = 1;
      ++kept;
      continue;
    }
    // g_j|A^T S_j|A^-1 g_j|A, the growth of D² when j joins A.
    detail::PairExtension<S> e;
    if (!detail::joinPair<S>(Sj, g, C, A, nA, j, y, t0, t1, &e))
      return Status::kNotPositiveDefinite;  // S_{A+j} is a principal block: S is not SPD
    accepted[j] = e.d2_increment <= thresholds[2] ? 1 : 0;
    kept += accepted[j];
  }

  S d2 = S(0);
  const Status joint = subsetD2(problem, accepted, ws, &d2);
  if (!ok(joint)) return joint;
  result->r = m - kept;
  result->d2 = d2;
  result->evaluated = drawn;
  result->budget_hit = budget_hit;
  return Status::kOk;
}

template Status validateOnePointRansac<float>(const Problem<float>&, const ValidationOptions&,
                                              const float*, const Workspace<float>&,
                                              std::uint8_t*, ValidationResult<float>*);
template Status validateOnePointRansac<double>(const Problem<double>&, const ValidationOptions&,
                                               const double*, const Workspace<double>&,
                                               std::uint8_t*, ValidationResult<double>*);

}  // namespace didslam::validation
