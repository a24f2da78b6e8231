// 1-point RANSAC (Civera et al. 2010; src/validation/onepoint_ransac.cpp)
// against an independent Eigen reference of the same rule, against HOHCT
// (= brute force, test_hohct) and JCBB on seeded problems, on planted gross
// outliers, and on degenerate input.
#include <didslam/validation.hpp>
#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "support/slow_build.hpp"
#include "validation/validation_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

BatchValidator<ConfigD>& validatorD(const ValidationOptions& o = ValidationOptions{}) {
  static BatchValidator<ConfigD> v;
  REQUIRE(ok(v.configure(o)));
  return v;
}

// Exact reference options for HOHCT and JCBB.
ValidationOptions exactOptions() {
  ValidationOptions o;
  o.max_rejected = kMaxRejectDepth;
  o.hypothesis_budget = std::int64_t(1) << 40;
  o.node_budget = std::int64_t(1) << 40;
  return o;
}

Eigen::Matrix2d block(const GeneratedProblem& p, int j, int i) {
  return p.S.block<2, 2>(2 * j, 2 * i);
}

// The rule of onepoint_ransac.cpp written again with Eigen, every hypothesis
// tried (the result when the adaptive count reaches every candidate):
// candidates are the individually compatible pairs; hypothesis i is supported
// by the candidates j with |g_j - S_ji S_ii^-1 g_i| <= threshold (i by
// itself); best = most supporters, ties by the smaller sum of squared
// residuals, then by the smaller D² of pair i alone; accept its supporters A and every other j whose D² grows by at
// most chi2(2) when j joins A (= g_j|A^T S_j|A^-1 g_j|A), computed directly.
std::vector<std::uint8_t> referenceOnePoint(const GeneratedProblem& p, double thresholdPx,
                                            double chi2two, int* nCandidates, int* support) {
  const int m = p.m;
  std::vector<bool> candidate(size_t(m), false);
  int nc = 0;
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector2d gj = p.g.segment<2>(2 * j);
    candidate[size_t(j)] = gj.dot(block(p, j, j).llt().solve(gj)) <= chi2two;
    nc += candidate[size_t(j)] ? 1 : 0;
  }
  *nCandidates = nc;
  int bestCount = 0;
  double bestSpread = 0.0, bestOwn = 0.0;
  std::uint64_t bestMask = 0;
  for (int i = 0; i < m; ++i) {
    if (!candidate[size_t(i)]) continue;
    const Eigen::Vector2d gi = p.g.segment<2>(2 * i);
    const Eigen::Vector2d a = block(p, i, i).llt().solve(gi);
    const double own = gi.dot(a);
    int count = 0;
    double spread = 0.0;
    std::uint64_t mask = 0;
    for (int j = 0; j < m; ++j) {
      if (!candidate[size_t(j)]) continue;
      const double e2 = j == i ? 0.0 : (p.g.segment<2>(2 * j) - block(p, j, i) * a).squaredNorm();
      if (e2 > thresholdPx * thresholdPx) continue;
      ++count;
      spread += e2;
      mask |= std::uint64_t(1) << j;
    }
    if (count > bestCount || (count == bestCount && spread < bestSpread) ||
        (count == bestCount && spread == bestSpread && own < bestOwn)) {
      bestCount = count;
      bestSpread = spread;
      bestOwn = own;
      bestMask = mask;
    }
  }
  *support = bestCount;
  std::vector<std::uint8_t> acc(size_t(m), 0);
  const double d2A = directD2(p, bestMask);
  for (int j = 0; j < m; ++j) {
    if (bestMask >> j & 1u) {
      acc[size_t(j)] = 1;
      continue;
    }
    acc[size_t(j)] = directD2(p, bestMask | (std::uint64_t(1) << j)) - d2A <= chi2two ? 1 : 0;
  }
  return acc;
}

}  // namespace

TEST_CASE("1-point RANSAC equals its Eigen reference when every hypothesis is tried") {
  // The default gate and a tight one (fewer supporters, more rescues).
  float threshold_px = ValidationOptions{}.one_point_threshold_px;
  SUBCASE("default threshold") {}
  SUBCASE("1 px") { threshold_px = 1.0f; }
  ValidationOptions o;
  o.one_point_threshold_px = threshold_px;
  o.one_point_success = 1.0f;  // the adaptive count reaches every candidate
  o.one_point_max_hypotheses = ConfigD::kMaxPairs;
  BatchValidator<ConfigD>& v = validatorD(o);
  ProblemRng rng(2010);
  const int kProblems = kSlowBuild ? 300 : 1500;
  int same = 0, exhaustive = 0;
  for (int i = 0; i < kProblems; ++i) {
    // m <= 13: with p = 1 - 1e-15, n_hyp = 34.5 / -log(1 - epsilon) reaches
    // every one of nc <= 13 candidates unless one hypothesis is supported by
    // all (nc log nc <= 34.5), and then every such one gives the same A.
    const int m = 1 + i % 13;
    GeneratorOptions go;
    go.outlier_min_sigma = rng.uniform(0.5, 4.0);
    go.outlier_max_sigma = go.outlier_min_sigma + rng.uniform(0.0, 30.0);
    go.pose_scale = rng.uniform(0.3, 3.0);
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, std::min(m, 8)), go);
    std::uint8_t acc[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), acc,
                          &res)));
    int nc = 0, support = 0;
    const std::vector<std::uint8_t> want =
        referenceOnePoint(p, o.one_point_threshold_px, v.threshold(2), &nc, &support);
    // Every candidate is drawn unless a hypothesis is supported by them all.
    if (support < nc) CHECK(res.evaluated == nc);
    CHECK(res.evaluated <= nc);
    if (res.evaluated == nc) ++exhaustive;
    CHECK_FALSE(res.budget_hit);
    const bool equal = std::equal(want.begin(), want.end(), acc);
    same += equal ? 1 : 0;
    CHECK(res.r == m - popcount(maskOf(acc, m)));
    const double direct = directD2(p, maskOf(acc, m));
    CHECK(std::fabs(res.d2 - direct) <= 1e-9 * direct + 1e-12);
    CHECK(res.threshold == v.threshold(2));
  }
  std::printf("1-point RANSAC vs its Eigen reference, %.0f px: %d/%d identical (%d exhaustive)\n",
              threshold_px, same, kProblems, exhaustive);
  // Only a support tie broken by a last-bit difference of the residual sum, or
  // a distance within rounding of chi2(2), could differ: measured 0 of 1500 at
  // either gate.
  CHECK(same == kProblems);
}

TEST_CASE("1-point RANSAC rejects planted gross outliers and keeps clear inliers") {
  BatchValidator<ConfigD>& v = validatorD();
  ProblemRng rng(71);
  const int kProblems = kSlowBuild ? 200 : 1000;
  int missedOutliers = 0, lostInliers = 0, outliers = 0, inliers = 0;
  for (int i = 0; i < kProblems; ++i) {
    const int m = 5 + i % 40;
    GeneratorOptions go;
    go.outlier_min_sigma = 20.0;  // gross: 20..40 sigma along the pair's widest axis
    go.outlier_max_sigma = 40.0;
    GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(1, std::max(1, m / 3)), go);
    // Clear inliers: the inlier innovations shrunk to half their spread, so
    // no inlier is near its gate (the unshrunk case is measured below).
    std::vector<bool> isOutlier(size_t(m), false);
    for (int j : p.outliers) isOutlier[size_t(j)] = true;
    const Eigen::LLT<Eigen::MatrixXd> llt(p.S);
    Eigen::VectorXd xi(2 * m);
    for (int k = 0; k < 2 * m; ++k) xi(k) = 0.5 * rng.normal();
    const Eigen::VectorXd clean = llt.matrixL() * xi;
    for (int j = 0; j < m; ++j)
      if (!isOutlier[size_t(j)]) p.g.segment<2>(2 * j) = clean.segment<2>(2 * j);
    std::uint8_t acc[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), acc,
                          &res)));
    for (int j = 0; j < m; ++j) {
      if (isOutlier[size_t(j)]) {
        ++outliers;
        missedOutliers += acc[j] ? 1 : 0;
      } else {
        ++inliers;
        lostInliers += acc[j] ? 0 : 1;
      }
    }
  }
  std::printf("1-point RANSAC, gross outliers: %d/%d outliers accepted, %d/%d inliers rejected\n",
              missedOutliers, outliers, lostInliers, inliers);
  CHECK(missedOutliers == 0);
  CHECK(lostInliers == 0);
}

TEST_CASE("1-point RANSAC accepts everything when nothing is wrong") {
  BatchValidator<ConfigD>& v = validatorD();
  ProblemRng rng(5);
  const int kProblems = kSlowBuild ? 200 : 1000;
  const double scales[] = {1.0, 0.5, 0.25};
  int allKept[3] = {};
  long pairs = 0, lost[3] = {};
  for (int i = 0; i < kProblems; ++i) {
    const int m = 1 + i % 40;
    const GeneratedProblem p = generateProblem(rng, m, 0);
    pairs += m;
    for (int k = 0; k < 3; ++k) {
      // g ~ N(0, scale² S).
      const Eigen::VectorXd g = scales[k] * p.g;
      std::uint8_t acc[ConfigD::kMaxPairs];
      ValidationResult<double> res;
      REQUIRE(ok(v.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), g.data(), acc,
                            &res)));
      allKept[k] += res.r == 0 ? 1 : 0;
      lost[k] += res.r;
    }
  }
  std::printf(
      "1-point RANSAC, no outliers, %d problems (m=1..40): all kept in %d / %d / %d of them, "
      "pairs rejected %.2f%% / %.3f%% / %.3f%% (g ~ N(0, S) / N(0, S/4) / N(0, S/16))\n",
      kProblems, allKept[0], allKept[1], allKept[2], 100.0 * double(lost[0]) / double(pairs),
      100.0 * double(lost[1]) / double(pairs), 100.0 * double(lost[2]) / double(pairs));
  // g ~ N(0, S): every pair outside A faces its own chi2(2, 0.95) gate, so
  // 5 % or more are lost, unlike under HOHCT's one joint gate — more, since
  // the pairs left out of A (and out of the candidates) are those with the
  // larger innovations. Measured 6.32 %.
  CHECK(double(lost[0]) / double(pairs) <= 0.075);
  // Well inside the gates nothing may be lost. At N(0, S/4) a hypothesis cut
  // short can leave an A biased towards its own pair (measured 2 of 1000
  // problems lose one pair); at N(0, S/16) none.
  CHECK(allKept[1] >= kProblems - kProblems / 100);
  CHECK(allKept[2] == kProblems);
}

TEST_CASE("1-point RANSAC against HOHCT (= brute force) and JCBB: agreement figures") {
  BatchValidator<ConfigD>& v = validatorD(exactOptions());
  ProblemRng rng(1001);
  // 600 in a slow build: the bounds hold on that prefix too (measured 64.5 %,
  // 5.3 %, 99.8 %, 1.09 %, 93.2 %, 4.3).
  const int kProblems = kSlowBuild ? 600 : 3000;
  int sameAsHohct = 0, sameAsJcbb = 0, compatible = 0, capped = 0;
  long pairs = 0, disagreeHohct = 0;
  long outliers = 0, outliersAcceptedOp = 0, outliersAcceptedHo = 0;
  long inliers = 0, inliersKeptOp = 0, inliersKeptHo = 0, outliersAcceptedIc = 0;
  double hypotheses = 0.0, usOp = 0.0, usHo = 0.0, usJc = 0.0;
  for (int i = 0; i < kProblems; ++i) {
    const int m = 2 + i % 19;  // up to 20: HOHCT exact at every level
    GeneratorOptions go;
    go.outlier_min_sigma = rng.uniform(0.5, 5.0);
    go.outlier_max_sigma = go.outlier_min_sigma + rng.uniform(0.0, 25.0);
    go.pose_scale = rng.uniform(0.3, 3.0);
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, std::min(m - 1, 5)), go);
    std::uint8_t accO[ConfigD::kMaxPairs], accH[ConfigD::kMaxPairs], accJ[ConfigD::kMaxPairs],
        accI[ConfigD::kMaxPairs];
    ValidationResult<double> ro, rh, rj, ri;
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    REQUIRE(ok(v.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), accO, &ro)));
    const auto t1 = Clock::now();
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accH, &rh)));
    const auto t2 = Clock::now();
    REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(p.S), p.g.data(), accJ, &rj)));
    const auto t3 = Clock::now();
    REQUIRE(ok(v.validate(ValidationMethod::kIndividual, viewOf(p.S), p.g.data(), accI, &ri)));
    usOp += std::chrono::duration<double, std::micro>(t1 - t0).count();
    usHo += std::chrono::duration<double, std::micro>(t2 - t1).count();
    usJc += std::chrono::duration<double, std::micro>(t3 - t2).count();
    REQUIRE_FALSE(rh.budget_hit);
    const std::uint64_t mo = maskOf(accO, m), mh = maskOf(accH, m), mj = maskOf(accJ, m);
    sameAsHohct += mo == mh ? 1 : 0;
    sameAsJcbb += mo == mj ? 1 : 0;
    compatible += directD2(p, mo) <= v.threshold(2 * popcount(mo)) ? 1 : 0;
    capped += ro.budget_hit ? 1 : 0;
    hypotheses += double(ro.evaluated);
    pairs += m;
    disagreeHohct += popcount(mo ^ mh);
    std::vector<bool> isOutlier(size_t(m), false);
    for (int j : p.outliers) isOutlier[size_t(j)] = true;
    for (int j = 0; j < m; ++j) {
      if (isOutlier[size_t(j)]) {
        ++outliers;
        outliersAcceptedOp += accO[j];
        outliersAcceptedHo += accH[j];
        outliersAcceptedIc += accI[j];
      } else {
        ++inliers;
        inliersKeptOp += accO[j];
        inliersKeptHo += accH[j];
      }
    }
  }
  std::printf(
      "1-point RANSAC on %d problems (m=2..20): same set as HOHCT %.2f%%, as JCBB %.2f%%; "
      "pairs decided differently from HOHCT %.2f%%; jointly compatible %.2f%%; mean "
      "hypotheses %.2f, capped %d\n"
      "  planted outliers accepted: onepoint %.2f%%, HOHCT %.2f%%, IC %.2f%%; inliers kept: "
      "onepoint %.2f%%, HOHCT %.2f%%\n"
      "  mean time per problem (not asserted%s): onepoint %.2f us, HOHCT %.2f us, JCBB %.2f us\n",
      kProblems, 100.0 * sameAsHohct / kProblems, 100.0 * sameAsJcbb / kProblems,
      100.0 * double(disagreeHohct) / double(pairs), 100.0 * compatible / kProblems,
      hypotheses / kProblems, capped, 100.0 * double(outliersAcceptedOp) / double(outliers),
      100.0 * double(outliersAcceptedHo) / double(outliers),
      100.0 * double(outliersAcceptedIc) / double(outliers),
      100.0 * double(inliersKeptOp) / double(inliers),
      100.0 * double(inliersKeptHo) / double(inliers), kSlowBuild ? ", slow build" : "",
      usOp / kProblems, usHo / kProblems,
      usJc / kProblems);
  // Measured at the defaults: same set as HOHCT 61.8 %, pairs decided
  // differently 5.9 %, jointly compatible 99.6 %, planted outliers accepted
  // 1.48 % (HOHCT 2.56 %, IC 4.79 %), inliers kept 92.6 %, 4.4 hypotheses. The
  // bounds sit a few standard errors out; a broken hypothesis residual,
  // rescue or adaptive count (~10 hypotheses without it) crosses them.
  CHECK(100.0 * sameAsHohct / kProblems >= 57.0);
  CHECK(100.0 * double(disagreeHohct) / double(pairs) <= 7.0);
  CHECK(100.0 * compatible / kProblems >= 98.0);
  CHECK(100.0 * double(outliersAcceptedOp) / double(outliers) <= 2.2);
  CHECK(100.0 * double(inliersKeptOp) / double(inliers) >= 91.0);
  CHECK(hypotheses / kProblems <= 6.0);
  CHECK(capped == 0);  // m <= 20 candidates < the cap of 100
}

TEST_CASE("1-point RANSAC is deterministic: same problem, same answer") {
  ProblemRng rng(99);
  GeneratorOptions go;
  go.outlier_min_sigma = 2.0;
  for (int i = 0; i < 50; ++i) {
    const int m = 3 + i;
    const GeneratedProblem p = generateProblem(rng, m, m / 4, go);
    static BatchValidator<ConfigD> a, b;
    std::uint8_t accA[ConfigD::kMaxPairs], accB[ConfigD::kMaxPairs], accC[ConfigD::kMaxPairs];
    ValidationResult<double> ra, rb, rc;
    REQUIRE(ok(a.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), accA, &ra)));
    // Something else in between must not change the answer.
    REQUIRE(ok(a.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accC, &rc)));
    REQUIRE(ok(a.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), accB, &rb)));
    CHECK(std::equal(accA, accA + m, accB));
    CHECK(ra.evaluated == rb.evaluated);
    CHECK(ra.d2 == rb.d2);
    REQUIRE(ok(b.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), accC, &rc)));
    CHECK(std::equal(accA, accA + m, accC));
    CHECK(ra.evaluated == rc.evaluated);
  }
}

TEST_CASE_TEMPLATE("1-point RANSAC on degenerate input", T, float, double) {
  using C = std::conditional_t<std::is_same_v<T, float>, ConfigF, ConfigD>;
  static BatchValidator<C> v;
  using M = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  std::uint8_t acc[C::kMaxPairs];
  ValidationResult<T> res;
  const ValidationMethod op = ValidationMethod::kOnePointRansac;
  SUBCASE("m = 0") {
    CHECK(ok(v.validate(op, ConstMatrixView<T>(nullptr, 0, 0, 0), nullptr, acc, &res)));
    CHECK(res.r == 0);
    CHECK(res.m == 0);
    CHECK(res.evaluated == 0);
    CHECK(res.method == op);
  }
  SUBCASE("m = 1: kept when individually compatible, rejected otherwise") {
    M S = M::Identity(2, 2);
    T g[2] = {T(1), T(1)};  // D² = 2 <= 5.99
    CHECK(ok(v.validate(op, viewOf(S), g, acc, &res)));
    CHECK(acc[0] == 1);
    CHECK(res.r == 0);
    CHECK(res.evaluated == 1);
    g[0] = T(3);  // D² = 10 > 5.99
    CHECK(ok(v.validate(op, viewOf(S), g, acc, &res)));
    CHECK(acc[0] == 0);
    CHECK(res.r == 1);
    CHECK(res.evaluated == 0);  // no candidate, no hypothesis
  }
  SUBCASE("not positive definite: a diagonal block, or S_AA") {
    M S = M::Identity(4, 4);
    S(3, 3) = T(-1);
    T g[4] = {T(0.1), T(0.1), T(0.1), T(0.1)};
    CHECK(v.validate(op, viewOf(S), g, acc, &res) == Status::kNotPositiveDefinite);
    // Blocks fine, S indefinite: S_10 = 1.5 I. Both pairs support each other
    // (g = 0), so S_AA = S, whose factorisation fails.
    S = M::Identity(4, 4);
    S(2, 0) = S(0, 2) = S(3, 1) = S(1, 3) = T(1.5);
    T z[4] = {T(0), T(0), T(0), T(0)};
    CHECK(v.validate(op, viewOf(S), z, acc, &res) == Status::kNotPositiveDefinite);
    // The same S with pair 1 far off: A = {0}, and the conditional
    // S_1|0 = I - 2.25 I fails.
    z[2] = T(2);
    CHECK(v.validate(op, viewOf(S), z, acc, &res) == Status::kNotPositiveDefinite);
  }
  SUBCASE("non-finite and malformed input") {
    M S = M::Identity(4, 4);
    T g[4] = {T(0.1), T(0.1), T(0.1), T(0.1)};
    S(2, 1) = std::numeric_limits<T>::quiet_NaN();
    CHECK(v.validate(op, viewOf(S), g, acc, &res) == Status::kNonFinite);
    CHECK(v.validate(op, ConstMatrixView<T>(S.data(), 4, 3, 4), g, acc, &res) ==
          Status::kInvalidArgument);
  }
}

TEST_CASE("1-point RANSAC options: the cap is flagged, bad values refused") {
  static BatchValidator<ConfigD> v;
  ValidationOptions o;
  o.one_point_max_hypotheses = 1;
  REQUIRE(ok(v.configure(o)));
  ProblemRng rng(3);
  GeneratorOptions go;
  go.outlier_min_sigma = 20.0;
  go.outlier_max_sigma = 30.0;
  int flagged = 0;
  for (int i = 0; i < 20; ++i) {
    const GeneratedProblem p = generateProblem(rng, 30, 10, go);
    std::uint8_t acc[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kOnePointRansac, viewOf(p.S), p.g.data(), acc,
                          &res)));
    CHECK(res.evaluated <= 1);
    flagged += res.budget_hit ? 1 : 0;
  }
  CHECK(flagged > 0);  // one hypothesis is rarely enough at a third outliers
  for (float t : {0.0f, -1.0f, std::numeric_limits<float>::infinity(),
                   std::numeric_limits<float>::quiet_NaN()}) {
    o = ValidationOptions{};
    o.one_point_threshold_px = t;
    CHECK(v.configure(o) == Status::kInvalidArgument);
  }
  for (float p : {0.0f, -0.5f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
    o = ValidationOptions{};
    o.one_point_success = p;
    CHECK(v.configure(o) == Status::kInvalidArgument);
  }
  o = ValidationOptions{};
  o.one_point_max_hypotheses = 0;
  CHECK(v.configure(o) == Status::kInvalidArgument);
  CHECK(std::string(toString(ValidationMethod::kOnePointRansac)) == "onepoint");
}
