// JCBB (SPEC §5) against HOHCT and the direct distance: always jointly
// compatible, never larger than HOHCT, and smaller exactly when joint
// compatibility fails to be hereditary along JCBB's branch.
#include <didslam/validation.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "validation/validation_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

BatchValidator<ConfigD>& exactValidator() {
  static BatchValidator<ConfigD> v;
  ValidationOptions o;
  o.max_rejected = kMaxRejectDepth;
  o.hypothesis_budget = std::int64_t(1) << 40;
  o.node_budget = std::int64_t(1) << 40;
  REQUIRE(ok(v.configure(o)));
  return v;
}

}  // namespace

TEST_CASE("JCBB is jointly compatible and never larger than HOHCT; how often it is smaller") {
  BatchValidator<ConfigD>& v = exactValidator();
  ProblemRng rng(17);
  const int kProblems = 6000;
  int smaller = 0, equal = 0;
  double worst = 0.0;
  for (int i = 0; i < kProblems; ++i) {
    const int m = 1 + i % 20;
    GeneratorOptions go;
    go.outlier_min_sigma = rng.uniform(0.5, 3.0);
    go.outlier_max_sigma = go.outlier_min_sigma + rng.uniform(0.0, 12.0);
    const GeneratedProblem p = generateProblem(rng, m, rng.uniformInt(0, std::min(m, 5)), go);
    std::uint8_t accJ[ConfigD::kMaxPairs], accH[ConfigD::kMaxPairs];
    ValidationResult<double> rj, rh;
    REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(p.S), p.g.data(), accJ, &rj)));
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accH, &rh)));
    CHECK_FALSE(rj.budget_hit);
    const std::uint64_t mask = maskOf(accJ, m);
    const int kept = popcount(mask);
    const double direct = directD2(p, mask);
    CHECK(direct <= v.threshold(2 * kept));  // jointly compatible
    CHECK(std::fabs(rj.d2 - direct) <= 1e-9 * direct + 1e-12);  // incremental D²
    CHECK(rj.r == m - kept);
    CHECK(rj.r >= rh.r);  // never more pairs than HOHCT (= brute force)
    if (rj.r > rh.r) ++smaller;
    if (rj.r == rh.r) ++equal;
    worst = std::max(worst, std::fabs(rj.d2 - direct) / std::max(direct, 1e-300));
  }
  std::printf(
      "JCBB vs HOHCT on %d problems (m=1..20): JCBB smaller in %d (%.2f%%), same size in %d; "
      "worst incremental-D2 error %.3g\n",
      kProblems, smaller, 100.0 * smaller / kProblems, equal, worst);
  CHECK(smaller + equal == kProblems);
}

TEST_CASE("constructed non-hereditary case: JCBB keeps 1 pair where HOHCT keeps 2") {
  // Two independent pairs, S = I. Pair 0 alone has D² = 7 > chi2(2, .95) = 5.99,
  // but with pair 1 (D² = 0.09) the set has D² = 7.09 <= chi2(4, .95) = 9.49:
  // jointly compatible, yet JCBB never extends the incompatible branch {0}.
  BatchValidator<ConfigD>& v = exactValidator();
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(4, 4);
  Eigen::VectorXd g(4);
  g << std::sqrt(7.0), 0.0, 0.3, 0.0;
  std::uint8_t acc[ConfigD::kMaxPairs];
  ValidationResult<double> res;
  REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(S), g.data(), acc, &res)));
  CHECK(res.r == 0);
  CHECK(acc[0] == 1);
  CHECK(acc[1] == 1);
  CHECK(res.d2 == doctest::Approx(7.09));
  REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(S), g.data(), acc, &res)));
  CHECK(res.r == 1);
  CHECK(acc[0] == 0);
  CHECK(acc[1] == 1);
  CHECK(res.d2 == doctest::Approx(0.09));
  // Individual compatibility rejects pair 0 too.
  REQUIRE(ok(v.validate(ValidationMethod::kIndividual, viewOf(S), g.data(), acc, &res)));
  CHECK(acc[0] == 0);
  CHECK(acc[1] == 1);
}

TEST_CASE("JCBB and HOHCT both catch blatant outliers") {
  // Even here JCBB can keep fewer pairs: an inlier near its own gate stops
  // JCBB's branch while HOHCT keeps it inside a compatible set.
  BatchValidator<ConfigD>& v = exactValidator();
  ProblemRng rng(5);
  int same = 0;
  for (int i = 0; i < 300; ++i) {
    const int m = rng.uniformInt(3, 20);
    GeneratorOptions go;
    go.outlier_min_sigma = 40.0;
    go.outlier_max_sigma = 60.0;
    const int planted = rng.uniformInt(0, 3);
    const GeneratedProblem p = generateProblem(rng, m, planted, go);
    std::uint8_t accJ[ConfigD::kMaxPairs], accH[ConfigD::kMaxPairs];
    ValidationResult<double> rj, rh;
    REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(p.S), p.g.data(), accJ, &rj)));
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), accH, &rh)));
    CHECK(rj.r >= rh.r);
    same += rj.r == rh.r ? 1 : 0;
    for (int j : p.outliers) {  // a 40-sigma outlier is always caught
      CHECK(accJ[j] == 0);
      CHECK(accH[j] == 0);
    }
  }
  std::printf("blatant outliers: JCBB and HOHCT reject the same count in %d of 300\n", same);
}
