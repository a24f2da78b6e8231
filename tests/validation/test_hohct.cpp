// HOHCT (SPEC §5, Algorithm 8) against independent references: brute-force
// enumeration with direct D² (validation_test_util.hpp), and the downdate
// D²_(all but R) = D² - w_R^T (L_RR)^-1 w_R against the direct distance.
#include <didslam/validation.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <vector>

#include "support/slow_build.hpp"
#include "validation/information_form.hpp"
#include "validation/validation_detail.hpp"
#include "validation/validation_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

BatchValidator<ConfigD>& exactValidatorD() {
  static BatchValidator<ConfigD> v;
  ValidationOptions o;
  o.max_rejected = kMaxRejectDepth;  // >= m - 1 for m <= 14: always exact
  o.hypothesis_budget = std::int64_t(1) << 40;
  REQUIRE(ok(v.configure(o)));
  return v;
}

double binom(int n, int k) {
  double c = 1.0;
  for (int i = 0; i < k; ++i) c = c * (n - i) / (i + 1);
  return c;
}

}  // namespace

TEST_CASE("HOHCT equals brute-force enumeration on seeded EKF-like problems (double)") {
  BatchValidator<ConfigD>& v = exactValidatorD();
  ProblemRng rng(20130662);
  // Every m in 1..14 300 times (100 in a slow build, support/slow_build.hpp).
  const int kProblems = kSlowBuild ? 1400 : 4200;
  int identical = 0, ties = 0, eq16 = 0;
  int histogram[15] = {};
  for (int i = 0; i < kProblems; ++i) {
    const int m = 1 + i % 14;
    const int planted = rng.uniformInt(0, std::min(m, 6));
    GeneratorOptions go;
    go.outlier_min_sigma = rng.uniform(0.5, 4.0);  // from invisible to blatant
    go.outlier_max_sigma = go.outlier_min_sigma + rng.uniform(0.0, 30.0);
    go.pose_scale = rng.uniform(0.3, 3.0);
    const GeneratedProblem p = generateProblem(rng, m, planted, go);
    std::uint8_t accepted[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accepted, &res)));
    CHECK_FALSE(res.budget_hit);
    const BruteForce bf = bruteForce(p, [&](int d) { return v.threshold(d); });
    const std::uint64_t mask = maskOf(accepted, m);
    const double direct = directD2(p, mask);
    CHECK(res.r == m - popcount(mask));
    CHECK(std::fabs(res.d2 - direct) <= 1e-9 * direct + 1e-12);  // the downdate, in situ
    CHECK(direct <= v.threshold(2 * popcount(mask)));
    if (mask == bf.mask) {
      ++identical;
    } else {
      // Only an exact tie of two same-size hypotheses may differ.
      const bool tie = popcount(mask) == bf.count && std::fabs(direct - bf.d2) <= 1e-9 * bf.d2;
      CHECK_MESSAGE(tie, "problem " << i << " m=" << m << " hohct=" << mask << " brute=" << bf.mask);
      ties += tie ? 1 : 0;
    }
    ++histogram[res.r];
    // Eq. 16: an exact answer at level r evaluated 1 + sum_{i<=r} C(m, i).
    double expected = 1.0;
    for (int l = 1; l <= std::min(res.r, m - 1); ++l) expected += binom(m, l);
    if (double(res.evaluated) == expected) ++eq16;
  }
  std::printf("HOHCT vs brute force (double): %d of %d identical, %d equal-D2 ties, %d differ\n",
              identical, kProblems, ties, kProblems - identical - ties);
  std::printf("  r histogram:");
  for (int r = 0; r <= 14; ++r)
    if (histogram[r]) std::printf(" r=%d:%d", r, histogram[r]);
  std::printf("\n  evaluated == 1 + sum C(m,i) (Eq. 16 + 1): %d of %d\n", eq16, kProblems);
  CHECK(identical + ties == kProblems);
  CHECK(eq16 == kProblems);
  CHECK(histogram[0] > 0);
  CHECK(histogram[3] > 0);  // outliers of every size were really planted
}

TEST_CASE("HOHCT in float agrees with double brute force on the rejected count") {
  static BatchValidator<ConfigF> v;
  ValidationOptions o;
  o.max_rejected = kMaxRejectDepth;
  o.hypothesis_budget = std::int64_t(1) << 40;
  REQUIRE(ok(v.configure(o)));
  BatchValidator<ConfigD>& vd = exactValidatorD();
  ProblemRng rng(77);
  const int kProblems = kSlowBuild ? 700 : 1400;
  int sameR = 0;
  for (int i = 0; i < kProblems; ++i) {
    const int m = 1 + i % 14;
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, std::min(m, 4)));
    const Eigen::MatrixXf Sf = p.S.cast<float>();
    const Eigen::VectorXf gf = p.g.cast<float>();
    std::uint8_t accepted[ConfigF::kMaxPairs];
    ValidationResult<float> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(Sf), gf.data(), accepted, &res)));
    const BruteForce bf = bruteForce(p, [&](int d) { return vd.threshold(d); });
    if (res.r == m - bf.count) ++sameR;
  }
  std::printf("HOHCT float vs double brute force: same r in %d of %d\n", sameR, kProblems);
  CHECK(sameR >= kProblems * 99 / 100);  // float rounding may flip a borderline gate
}

TEST_CASE("downdate formula equals the direct D² to 1e-9 relative") {
  ProblemRng rng(4242);
  double worst = 0.0;
  int cases = 0;
  for (int i = 0; i < 400; ++i) {
    const int m = rng.uniformInt(2, 40);
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, 3));
    const int n = 2 * m;
    // Independent reference of L = S^-1 and w = L g (Eigen, test side).
    const Eigen::LLT<Eigen::MatrixXd> llt(p.S);
    const Eigen::MatrixXd L = llt.solve(Eigen::MatrixXd::Identity(n, n));
    const Eigen::VectorXd w = L * p.g;
    const double d2 = p.g.dot(w);
    for (int t = 0; t < 5; ++t) {
      const int rsize = rng.uniformInt(1, std::min(4, m - 1));
      std::vector<int> R;
      while (int(R.size()) < rsize) {
        const int j = rng.uniformInt(0, m - 1);
        if (std::find(R.begin(), R.end(), j) == R.end()) R.push_back(j);
      }
      Eigen::MatrixXd LRR(2 * rsize, 2 * rsize);
      Eigen::VectorXd wR(2 * rsize);
      for (int a = 0; a < 2 * rsize; ++a) {
        const int pa = 2 * R[a / 2] + a % 2;
        wR(a) = w(pa);
        for (int b = 0; b < 2 * rsize; ++b) LRR(a, b) = L(pa, 2 * R[b / 2] + b % 2);
      }
      const double downdated = d2 - wR.dot(LRR.llt().solve(wR));
      std::uint64_t keep = (m == 64) ? ~std::uint64_t(0) : (std::uint64_t(1) << m) - 1;
      for (int j : R) keep &= ~(std::uint64_t(1) << j);
      const double direct = directD2(p, keep);
      const double rel = std::fabs(downdated - direct) / direct;
      CHECK(rel < 1e-9);
      worst = std::max(worst, rel);
      ++cases;
    }
  }
  std::printf("downdate vs direct D2: %d cases, worst relative difference %.3g\n", cases, worst);
}

TEST_CASE("HOHCT's reported D² equals the direct D² for large m and for the greedy path") {
  static BatchValidator<ConfigD> v;
  ProblemRng rng(99);
  double worst = 0.0;
  int greedy = 0;
  for (int i = 0; i < 200; ++i) {
    const int m = rng.uniformInt(15, 64);
    const int planted = rng.uniformInt(0, 6);  // beyond r_max = 3 sometimes
    GeneratorOptions go;
    go.outlier_min_sigma = 5.0;
    const GeneratedProblem p = generateProblem(rng, m, planted, go);
    std::uint8_t accepted[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accepted, &res)));
    std::uint64_t mask = 0;
    int kept = 0;
    for (int j = 0; j < m; ++j) kept += accepted[j];
    // directD2 takes a 64-bit mask: build it only over the kept pairs.
    for (int j = 0; j < m; ++j)
      if (accepted[j]) mask |= std::uint64_t(1) << j;
    const double direct = directD2(p, mask);
    const double rel = std::fabs(res.d2 - direct) / std::max(direct, 1e-300);
    CHECK(rel < 1e-9);
    CHECK(direct <= v.threshold(2 * kept));  // jointly compatible, also when greedy
    CHECK(res.r == m - kept);
    worst = std::max(worst, rel);
    greedy += res.budget_hit ? 1 : 0;
  }
  std::printf("HOHCT m=15..64: worst |d2 - direct| / direct = %.3g; %d greedy fallbacks\n", worst,
              greedy);
  CHECK(greedy > 0);
}

// Level 1 is decided by the bound q_j <= w_j^T S_jj w_j (hohct.cpp): only the
// pairs the bound cannot rule out get their D² computed. These check that the
// answer is still the exhaustive one: against every single removal's direct
// D² at m beyond brute force, with the bound loose (pose-correlated pairs) and
// exact (uncorrelated pairs, S block-diagonal), and on an exact tie.
namespace {

// Per problem: the direct D² of the full set and of every single removal;
// when the full set fails its gate and the best single removal passes, HOHCT
// must answer at level 1, with that removal (or one tied with it to the
// scalar's rounding). S is the validator's scalar: float is the engine's.
template <typename S>
void levelOneByBound(double tieTolerance) {
  static BatchValidator<typename std::conditional<sizeof(S) == 8, ConfigD, ConfigF>::type> v;
  ProblemRng rng(20261224 + sizeof(S));
  int levelOne = 0, computedFew = 0;
  for (int i = 0; i < 300; ++i) {
    const int m = rng.uniformInt(2, 32);
    GeneratorOptions go;
    go.pose_scale = i % 3 == 0 ? 0.0 : rng.uniform(0.05, 3.0);  // 0: the bound is exact
    go.outlier_min_sigma = rng.uniform(0.5, 4.0);
    go.outlier_max_sigma = go.outlier_min_sigma + rng.uniform(0.0, 20.0);
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, 1), go);
    const Eigen::Matrix<S, -1, -1> Sm = p.S.cast<S>();
    const Eigen::Matrix<S, -1, 1> g = p.g.cast<S>();
    std::uint8_t accepted[ConfigD::kMaxPairs];
    ValidationResult<S> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(Sm), g.data(), accepted, &res)));
    const std::uint64_t all = (std::uint64_t(1) << m) - 1;
    int best = -1;
    double bestD2 = 0.0;
    for (int j = 0; j < m; ++j) {
      const double d2 = directD2(p, all & ~(std::uint64_t(1) << j));
      if (best < 0 || d2 < bestD2) {
        best = j;
        bestD2 = d2;
      }
    }
    const double full = directD2(p, all);
    // Clear of the gates by the tolerance, so float rounding cannot flip them.
    const double gateFull = double(v.threshold(2 * m)), gateOne = double(v.threshold(2 * m - 2));
    if (full > gateFull * (1 + tieTolerance) && bestD2 < gateOne * (1 - tieTolerance))
      CHECK_MESSAGE(res.r == 1, "problem " << i << " m=" << m << " r=" << res.r);
    if (res.r != 1) continue;
    ++levelOne;
    int rejected = -1;
    for (int j = 0; j < m; ++j)
      if (!accepted[j]) rejected = j;
    const double chosen = directD2(p, all & ~(std::uint64_t(1) << rejected));
    CHECK_MESSAGE((rejected == best || std::fabs(chosen - bestD2) <= tieTolerance * bestD2),
                  "problem " << i << " m=" << m << " rejected " << rejected << " best " << best);
    CHECK(double(res.d2) == doctest::Approx(chosen).epsilon(tieTolerance));
    CHECK(res.leaves >= 1);
    CHECK(res.leaves <= m);
    CHECK(res.evaluated == 1 + m);  // every hypothesis of the level decided
    computedFew += res.leaves < m ? 1 : 0;
  }
  std::printf("HOHCT level 1 by bound (%s): %d problems answered at level 1, %d with fewer D² "
              "computed than hypotheses\n",
              sizeof(S) == 8 ? "double" : "float", levelOne, computedFew);
  CHECK(levelOne > 50);
  CHECK(computedFew > 0);  // the bound really rules hypotheses out
}

}  // namespace

// Level 1 is decided by the bound q_j <= w_j^T S_jj w_j (hohct.cpp): only the
// pairs the bound cannot rule out get their D² computed. The answer must still
// be the exhaustive one, at m beyond brute force, with the bound loose
// (pose-correlated pairs) and exact (uncorrelated pairs, S block-diagonal).
TEST_CASE("HOHCT's level 1 by bound picks the smallest direct D² of all single removals") {
  levelOneByBound<double>(1e-9);
  levelOneByBound<float>(1e-3);
}

// An exact tie: the two bounds are equal too, so the search meets the tied
// pairs in pair order and keeps the first; the explicit tie rule in
// boundedLevelOne (for a tie met out of pair order) is not reached here.
TEST_CASE("HOHCT's level 1 by bound breaks an exact tie as the exhaustive sweep: smaller pair") {
  static BatchValidator<ConfigD> v;
  const int m = 10;
  // S = I and g = 0 but pairs 3 and 7 at (5, 0): D² = 50 > chi2(20) = 31.4,
  // and removing either leaves 25 <= chi2(18) = 28.9 — the same D² both ways.
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(2 * m, 2 * m);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * m);
  g(2 * 3) = 5.0;
  g(2 * 7) = 5.0;
  std::uint8_t accepted[ConfigD::kMaxPairs];
  ValidationResult<double> res;
  REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(S), g.data(), accepted, &res)));
  CHECK(res.r == 1);
  CHECK(accepted[3] == 0);
  CHECK(accepted[7] == 1);
  CHECK(res.d2 == doctest::Approx(25.0).epsilon(1e-12));
}

namespace {

// A validator workspace of capacity M on the heap (the test side), as
// BatchValidator lays one out.
template <typename S>
struct OwnedWorkspace {
  explicit OwnedWorkspace(int M)
      : matrix(std::size_t(4) * M * M), a(2 * M), b(2 * M), c(2 * M), d(2 * M), blocks(3 * M),
        depthFactor(4 * kMaxRejectDepth * kMaxRejectDepth), depthVec(2 * kMaxRejectDepth + 2),
        depthD2(kMaxRejectDepth + 1), nodeD2(M + 1), index(M + 1), nodeCount(M + 1),
        bestIndex(M + 1), stage(M + 1) {
    ws.capacity = M;
    ws.matrix = matrix.data();
    ws.vec_a = a.data();
    ws.vec_b = b.data();
    ws.vec_c = c.data();
    ws.vec_d = d.data();
    ws.pair_blocks = blocks.data();
    ws.depth_factor = depthFactor.data();
    ws.depth_vec = depthVec.data();
    ws.depth_d2 = depthD2.data();
    ws.node_d2 = nodeD2.data();
    ws.index = index.data();
    ws.node_count = nodeCount.data();
    ws.best_index = bestIndex.data();
    ws.stage = stage.data();
  }
  std::vector<S> matrix, a, b, c, d, blocks, depthFactor, depthVec, depthD2, nodeD2;
  std::vector<int> index, nodeCount, bestIndex;
  std::vector<std::uint8_t> stage;
  validation::Workspace<S> ws;
};

template <typename S>
void compareSweeps() {
  constexpr int M = 40;
  OwnedWorkspace<S> own(M);
  std::vector<S> thresholds(2 * M + 1);
  REQUIRE(ok(validation::fillThresholds(0.95, 2 * M, thresholds.data())));
  ValidationOptions o;  // r_max = 3: levels 2 and 3 are where the sweeps differ
  ProblemRng rng(sizeof(S) * 1000 + 7);
  int deep = 0, level2 = 0;
  for (int i = 0; i < 400; ++i) {
    const int m = rng.uniformInt(3, M);
    GeneratorOptions go;  // clear outliers, so that most answers come from levels 2 and 3
    go.outlier_min_sigma = 5.0;
    go.outlier_max_sigma = 25.0;
    const GeneratedProblem gp = generateProblem(rng, m, rng.uniformInt(2, 3), go);
    const Eigen::Matrix<S, -1, -1> Sm = gp.S.cast<S>();
    const Eigen::Matrix<S, -1, 1> g = gp.g.cast<S>();
    validation::Problem<S> problem;
    problem.m = m;
    problem.g = g.data();
    problem.S_joint = ConstMatrixView<S>(Sm.data(), 2 * m, 2 * m, 2 * m);
    std::uint8_t accV[M], accG[M];
    ValidationResult<S> resV, resG;
    const Status sV = validation::validateHohct(problem, o, thresholds.data(), own.ws, accV, &resV);
    const Status sG = validation::detail::validateHohctGenericSweep(problem, o, thresholds.data(),
                                                                    own.ws, accG, &resG);
    REQUIRE(sV == sG);
    if (!ok(sV)) continue;
    CHECK(std::memcmp(accV, accG, std::size_t(m)) == 0);
    // Bit for bit. D² = D²_full - (removed + q) cancels most of q's low bits,
    // so a one-ulp change in a leaf's q shows in some problems only: a
    // division in place of the multiply by a reciprocal fails this, a swap
    // of two subtractions did not in these 400 problems (both tried).
    CHECK(std::memcmp(&resV.d2, &resG.d2, sizeof(S)) == 0);
    CHECK(resV.r == resG.r);
    CHECK(resV.evaluated == resG.evaluated);
    CHECK(resV.leaves == resG.leaves);
    CHECK(resV.budget_hit == resG.budget_hit);
    deep += resV.r == 3 ? 1 : 0;  // answered by level 3's sweep
    level2 += resV.r == 2 ? 1 : 0;
  }
  std::printf("HOHCT vectorised vs generic sweep (%s): 400 problems, %d answered at level 2, %d "
              "at level 3\n",
              sizeof(S) == 8 ? "double" : "float", level2, deep);
  CHECK(level2 > 50);
  CHECK(deep > 50);
}

}  // namespace

TEST_CASE("HOHCT's vectorised sweeps give the generic sweep's answers bit for bit") {
  compareSweeps<double>();
  compareSweeps<float>();
}

namespace {

// L = A^T A from a lower-triangular A (A = C^-1), summed as buildInformation
// documents it: L(j, j) of an even j one sum from row j, every other entry
// L(i, j), i >= j, two partial sums over k = i, i+2, ... and k = i+1, i+3,
// ..., added at the end.
template <typename S>
S orderedEntry(const std::vector<S>& A, int n, int i, int j) {
  const S* ai = &A[std::size_t(i) * std::size_t(n)];
  const S* aj = &A[std::size_t(j) * std::size_t(n)];
  if (i == j && j % 2 == 0) {
    S d = S(0);
    for (int k = j; k < n; ++k) d += aj[k] * aj[k];
    return d;
  }
  S p0 = S(0), p1 = S(0);
  for (int k = i; k < n; ++k) (((k - i) % 2 == 0) ? p0 : p1) += ai[k] * aj[k];
  return p0 + p1;
}

template <typename S>
void checkInformation() {
  ProblemRng rng(4242u);
  int checked = 0;
  for (int n = 2; n <= 64; n += 2) {
    // The strict upper triangle a sentinel: read, it would change L; it must
    // come back as it went in.
    std::vector<S> A(std::size_t(n) * std::size_t(n), S(7));
    Eigen::Matrix<double, -1, -1> Ad = Eigen::Matrix<double, -1, -1>::Zero(n, n);
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r) {
        const S v = S(r == c ? rng.uniform(0.5, 2.0) : rng.uniform(-1.0, 1.0));
        A[std::size_t(c) * std::size_t(n) + std::size_t(r)] = v;
        Ad(r, c) = double(v);
      }
    const std::vector<S> A0 = A;
    validation::detail::buildInformation(MatrixView<S>{A.data(), n, n, n});
    const Eigen::Matrix<double, -1, -1> Lref = Ad.transpose() * Ad;
    const double tol = std::is_same<S, float>::value ? 1e-4 : 1e-12;
    for (int j = 0; j < n; ++j)
      for (int i = j; i < n; ++i) {
        const S got = A[std::size_t(j) * std::size_t(n) + std::size_t(i)];
        const S want = orderedEntry(A0, n, i, j);
        REQUIRE(std::memcmp(&got, &want, sizeof(S)) == 0);  // bit for bit
        CHECK(std::abs(double(got) - Lref(i, j)) <= tol * (1.0 + std::abs(Lref(i, j))));
        if (i > j)  // the strict upper triangle left as it was
          CHECK(A[std::size_t(i) * std::size_t(n) + std::size_t(j)] ==
                A0[std::size_t(i) * std::size_t(n) + std::size_t(j)]);
        ++checked;
      }
  }
  CHECK(checked == 23408);  // sum over n = 2, 4, ..., 64 of n (n + 1) / 2
}

}  // namespace

TEST_CASE("the information form L = C^-T C^-1: Eigen's product, each entry summed in its "
          "documented order bit for bit, the upper triangle untouched") {
  checkInformation<double>();
  checkInformation<float>();
}
