// JCBB, Joint Compatibility Branch and Bound (Neira & Tardós 2001; SPEC §5),
// kept beside HOHCT for comparison on the same inputs.
//
// Depth-first search of the binary interpretation tree: at depth j pair j is
// accepted (first) or rejected. A branch is only extended while its partial
// hypothesis K stays jointly compatible, D²_K <= chi2(2|K|, tau), and a child
// is only entered when accepted + remaining could still exceed the best
// count (pruning on "<= best", as in the original). Consequence: a leaf is
// reached only when it is strictly larger than the best so far, so among
// hypotheses of equal size JCBB keeps the first in accept-first depth-first
// order; the D² tie rule of SPEC §5 is applied at the leaf but cannot fire
// under this pruning. The original's pruning is kept so that the comparison
// with HOHCT is fair to JCBB.
//
// D² grows incrementally along a branch: the Cholesky factor of S_KK gains
// two rows per accepted pair (O(|K|^2) per node), and backtracking only
// truncates it. The search is iterative (explicit per-depth state in the
// workspace), so the stack does not grow with m.
//
// Joint compatibility is not hereditary (a compatible set can contain a pair
// that fails chi2(2, tau) alone), and JCBB never extends an incompatible
// partial hypothesis, so it can return fewer pairs than HOHCT, which equals
// brute-force enumeration. The node budget bounds the worst case (Eq. 17);
// at the budget JCBB returns its best so far, flagged.
#include <didslam/validation.hpp>

#include "validation/validation_detail.hpp"

namespace didslam::validation {

template <typename S>
Status validateJcbb(const Problem<S>& problem, const ValidationOptions& options,
                    const S* thresholds, const Workspace<S>& ws, std::uint8_t* accepted,
                    ValidationResult<S>* result) {
  const Status checked = checkProblem(problem, ws.capacity);
  if (!ok(checked)) return checked;
  if (options.node_budget < 1) return Status::kInvalidArgument;
  const int m = problem.m;
  const int n = 2 * m;
  const ConstMatrixView<S> Sj = problem.S_joint;
  const S* g = problem.g;
  *result = ValidationResult<S>{};
  result->method = ValidationMethod::kJcbb;
  result->m = m;

  const MatrixView<S> C{ws.matrix, n, n, n > 0 ? n : 1};  // factor of S_KK
  S* yK = ws.vec_a;          // C^-1 g_K
  S* t0 = ws.vec_c;
  S* t1 = ws.vec_d;
  int* K = ws.index;        // accepted pairs along the branch
  int* count = ws.node_count;  // |K| at each depth
  S* node_d2 = ws.node_d2;      // D²_K at each depth
  std::uint8_t* stage = ws.stage;  // 0: fresh, 1: accept tried, 2: both tried

  int bestCount = 0;
  S bestD2 = S(0);  // the empty hypothesis: jointly compatible
  std::int64_t nodes = 1;
  std::int64_t leaves = 0;
  bool budget_hit = false;

  count[0] = 0;
  node_d2[0] = S(0);
  stage[0] = 0;
  int j = 0;
  while (true) {
    if (j == m) {  // leaf: a complete hypothesis
      ++leaves;
      const int k = count[m];
      if (k > bestCount || (k == bestCount && node_d2[m] < bestD2)) {
        bestCount = k;
        bestD2 = node_d2[m];
        for (int a = 0; a < k; ++a) ws.best_index[a] = K[a];
      }
      if (j == 0) break;
      --j;
      continue;
    }
    const int k = count[j];
    if (stage[j] == 0) {
      stage[j] = 1;
      if (k + (m - j) <= bestCount) continue;  // accept child cannot win
      if (nodes >= options.node_budget) {
        budget_hit = true;
        break;
      }
      ++nodes;
      // Accept child: grow D²_K by pair j (Eq. 15, incrementally).
      const int rows = 2 * k;
      detail::PairExtension<S> e;
      if (!detail::joinPair<S>(Sj, g, C, K, k, j, yK, t0, t1, &e))
        return Status::kNotPositiveDefinite;  // S_KK is a principal block of S: S is not SPD
      const S d2 = node_d2[j] + e.d2_increment;
      if (!(d2 <= thresholds[rows + 2])) continue;  // not jointly compatible
      detail::storeExtension(C, rows, t0, t1, e);
      yK[rows] = e.y0;
      yK[rows + 1] = e.y1;
      K[k] = j;
      count[j + 1] = k + 1;
      node_d2[j + 1] = d2;
      stage[j + 1] = 0;
      ++j;
      continue;
    }
    if (stage[j] == 1) {
      stage[j] = 2;
      if (k + (m - j - 1) <= bestCount) continue;  // reject child cannot win
      if (nodes >= options.node_budget) {
        budget_hit = true;
        break;
      }
      ++nodes;
      count[j + 1] = k;
      node_d2[j + 1] = node_d2[j];
      stage[j + 1] = 0;
      ++j;
      continue;
    }
    if (j == 0) break;
    --j;
  }

  for (int a = 0; a < m; ++a) accepted[a] = 0;
  for (int a = 0; a < bestCount; ++a) accepted[ws.best_index[a]] = 1;
  result->r = m - bestCount;
  result->d2 = bestD2;
  result->threshold = thresholds[2 * bestCount];
  result->evaluated = nodes;
  result->leaves = leaves;
  result->budget_hit = budget_hit;
  return Status::kOk;
}

template Status validateJcbb<float>(const Problem<float>&, const ValidationOptions&, const float*,
                                    const Workspace<float>&, std::uint8_t*,
                                    ValidationResult<float>*);
template Status validateJcbb<double>(const Problem<double>&, const ValidationOptions&,
                                     const double*, const Workspace<double>&, std::uint8_t*,
                                     ValidationResult<double>*);

}  // namespace didslam::validation
