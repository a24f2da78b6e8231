// Bounds and errors: each budget (r_max, HOHCT hypotheses, JCBB nodes) cut
// short gives a flagged, jointly compatible result; bad input gives a status.
#include <didslam/validation.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>
#include <limits>

#include "validation/validation_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

// m = 20 with 4 blatant outliers: the exact answer is level 4.
GeneratedProblem fourOutliers(std::uint64_t seed) {
  ProblemRng rng(seed);
  GeneratorOptions go;
  go.outlier_min_sigma = 25.0;
  go.outlier_max_sigma = 40.0;
  return generateProblem(rng, 20, 4, go);
}

template <typename ConfigT>
void checkCompatible(const GeneratedProblem& p, const std::uint8_t* acc,
                     const ValidationResult<typename ConfigT::Scalar>& res,
                     const BatchValidator<ConfigT>& v) {
  const std::uint64_t mask = maskOf(acc, p.m);
  const int kept = popcount(mask);
  CHECK(res.r == p.m - kept);
  CHECK(directD2(p, mask) <= double(v.threshold(2 * kept)) * (1.0 + 1e-6));
}

}  // namespace

TEST_CASE("HOHCT past r_max: greedy removal, flagged, jointly compatible") {
  static BatchValidator<ConfigD> v;
  ValidationOptions o;
  o.max_rejected = 2;  // the answer needs 4
  REQUIRE(ok(v.configure(o)));
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const GeneratedProblem p = fourOutliers(seed);
    std::uint8_t acc[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), acc, &res)));
    CHECK(res.budget_hit);
    CHECK(res.r >= 4);
    checkCompatible(p, acc, res, v);
    for (int j : p.outliers) CHECK(acc[j] == 0);
    // 1 + C(20,1) + C(20,2) hypotheses decided, then greedy pair trials.
    // Level 1 computes only the hypotheses its bound cannot rule out (at
    // least the best), level 2 all of its 190.
    CHECK(res.leaves >= 1 + 190);
    CHECK(res.leaves <= 20 + 190);
    CHECK(res.evaluated > 1 + 20 + 190);
  }
}

TEST_CASE("HOHCT past its hypothesis budget: greedy removal, flagged, jointly compatible") {
  static BatchValidator<ConfigD> v;
  for (std::int64_t budget : {std::int64_t(1), std::int64_t(21), std::int64_t(100)}) {
    ValidationOptions o;
    o.max_rejected = 16;
    o.hypothesis_budget = budget;  // 1: no level; 21: level 1 only; 100: not level 2 (211)
    REQUIRE(ok(v.configure(o)));
    const GeneratedProblem p = fourOutliers(7);
    std::uint8_t acc[ConfigD::kMaxPairs];
    ValidationResult<double> res;
    REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), acc, &res)));
    CHECK(res.budget_hit);
    if (budget >= 21) {  // level 1 decided, its best at least computed
      CHECK(res.leaves >= 1);
      CHECK(res.leaves <= 20);
      CHECK(res.evaluated > 21);  // and then greedy pair trials
    } else {
      CHECK(res.leaves == 0);
    }
    checkCompatible(p, acc, res, v);
  }
  // With enough budget the same problem is solved exactly at level 4.
  ValidationOptions o;
  o.max_rejected = 16;
  o.hypothesis_budget = 1 + 20 + 190 + 1140 + 4845;
  REQUIRE(ok(v.configure(o)));
  const GeneratedProblem p = fourOutliers(7);
  std::uint8_t acc[ConfigD::kMaxPairs];
  ValidationResult<double> res;
  REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), acc, &res)));
  CHECK_FALSE(res.budget_hit);
  CHECK(res.r == 4);
  CHECK(res.evaluated == o.hypothesis_budget);
}

TEST_CASE("JCBB past its node budget: best so far, flagged, jointly compatible") {
  static BatchValidator<ConfigD> v;
  for (std::int64_t budget : {std::int64_t(1), std::int64_t(5), std::int64_t(40)}) {
    ValidationOptions o;
    o.node_budget = budget;
    REQUIRE(ok(v.configure(o)));
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const GeneratedProblem p = fourOutliers(seed);
      std::uint8_t acc[ConfigD::kMaxPairs];
      ValidationResult<double> res;
      REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(p.S), p.g.data(), acc, &res)));
      CHECK(res.budget_hit);
      CHECK(res.evaluated <= budget);
      checkCompatible(p, acc, res, v);
    }
  }
}

TEST_CASE("the float validators honour the budgets too") {
  static BatchValidator<ConfigF> v;
  ValidationOptions o;
  o.max_rejected = 1;
  o.node_budget = 10;
  REQUIRE(ok(v.configure(o)));
  const GeneratedProblem p = fourOutliers(3);
  const Eigen::MatrixXf Sf = p.S.cast<float>();
  const Eigen::VectorXf gf = p.g.cast<float>();
  std::uint8_t acc[ConfigF::kMaxPairs];
  ValidationResult<float> res;
  REQUIRE(ok(v.validate(ValidationMethod::kHohct, viewOf(Sf), gf.data(), acc, &res)));
  CHECK(res.budget_hit);
  checkCompatible(p, acc, res, v);
  REQUIRE(ok(v.validate(ValidationMethod::kJcbb, viewOf(Sf), gf.data(), acc, &res)));
  CHECK(res.budget_hit);
  checkCompatible(p, acc, res, v);
}

TEST_CASE("bad input and bad options are reported, never crash") {
  static BatchValidator<ConfigD> v;
  std::uint8_t acc[ConfigD::kMaxPairs];
  ValidationResult<double> res;
  const ValidationMethod all[] = {ValidationMethod::kNone, ValidationMethod::kIndividual,
                                  ValidationMethod::kHohct, ValidationMethod::kJcbb,
                                  ValidationMethod::kOnePointRansac};
  // m over capacity.
  const int mBig = ConfigD::kMaxPairs + 1;
  Eigen::MatrixXd Sbig = Eigen::MatrixXd::Identity(2 * mBig, 2 * mBig);
  Eigen::VectorXd gbig = Eigen::VectorXd::Zero(2 * mBig);
  // Not positive definite, and non-finite.
  Eigen::MatrixXd Sbad = Eigen::MatrixXd::Identity(4, 4);
  Sbad(3, 3) = -1.0;
  Eigen::MatrixXd Snan = Eigen::MatrixXd::Identity(4, 4);
  Snan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd g4 = Eigen::VectorXd::Constant(4, 0.1);
  for (ValidationMethod method : all) {
    CHECK(v.validate(method, viewOf(Sbig), gbig.data(), acc, &res) == Status::kCapacityExceeded);
    CHECK(v.validate(method, viewOf(Sbad), g4.data(), acc, &res) == Status::kNotPositiveDefinite);
    CHECK(v.validate(method, viewOf(Snan), g4.data(), acc, &res) == Status::kNonFinite);
    CHECK(v.validate(method, ConstMatrixView<double>(Sbad.data(), 4, 3, 4), g4.data(), acc,
                     &res) == Status::kInvalidArgument);
    // m = 0 is a valid, empty problem.
    CHECK(ok(v.validate(method, ConstMatrixView<double>(nullptr, 0, 0, 0), nullptr, acc, &res)));
    CHECK(res.r == 0);
  }
  ValidationOptions o;
  o.confidence = 1.0;
  CHECK(v.configure(o) == Status::kInvalidArgument);
  o = ValidationOptions{};
  o.max_rejected = kMaxRejectDepth + 1;
  CHECK(v.configure(o) == Status::kInvalidArgument);
  o = ValidationOptions{};
  o.node_budget = 0;
  CHECK(v.configure(o) == Status::kInvalidArgument);
  CHECK(v.options().confidence == 0.95);  // unchanged by the failed calls
  o = ValidationOptions{};
  o.confidence = 0.99;
  REQUIRE(ok(v.configure(o)));
  CHECK(v.threshold(2) == doctest::Approx(-2.0 * std::log(0.01)).epsilon(1e-12));
  CHECK(v.threshold(0) == 0.0);
}

TEST_CASE("a validator without its own matrix answers the same in a lent one") {
  using Owning = BatchValidator<ConfigD, ConfigD::kMaxMeasurements>;
  using Lent = BatchValidator<ConfigD, ConfigD::kMaxMeasurements, false>;
  static Owning owning;
  static Lent lent;
  CHECK(sizeof(Lent) + sizeof(double) * std::size_t(Lent::kRows) * Lent::kRows <=
        sizeof(Owning) + sizeof(double));  // the matrix is what it leaves out
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const GeneratedProblem p = fourOutliers(seed);
    std::vector<double> matrix(std::size_t(Lent::matrixScalars(p.m)),
                               std::numeric_limits<double>::quiet_NaN());
    for (const ValidationMethod method :
         {ValidationMethod::kNone, ValidationMethod::kIndividual, ValidationMethod::kHohct,
          ValidationMethod::kJcbb, ValidationMethod::kOnePointRansac}) {
      std::uint8_t want[ConfigD::kMaxMeasurements];
      std::uint8_t got[ConfigD::kMaxMeasurements];
      ValidationResult<double> wantRes, gotRes;
      REQUIRE(ok(owning.validate(method, viewOf(p.S), p.g.data(), want, &wantRes)));
      REQUIRE(ok(lent.validate(method, viewOf(p.S), p.g.data(), got, &gotRes, matrix.data())));
      for (int j = 0; j < p.m; ++j) CHECK(got[j] == want[j]);
      CHECK(gotRes.r == wantRes.r);
      CHECK(gotRes.d2 == wantRes.d2);
      CHECK(gotRes.evaluated == wantRes.evaluated);
    }
    // Without a lent matrix it refuses rather than work nowhere.
    std::uint8_t acc[ConfigD::kMaxMeasurements];
    ValidationResult<double> res;
    CHECK(lent.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), acc, &res) ==
          Status::kInvalidArgument);
    CHECK(lent.validate(ValidationMethod::kHohct, viewOf(p.S), p.g.data(), acc, &res, nullptr) ==
          Status::kInvalidArgument);
  }
}
