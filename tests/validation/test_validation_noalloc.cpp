// The validators allocate nothing (SPEC §11): the run-time allocation counter
// (tests/support/alloc_counter.hpp) reads 0 over every method (1-point RANSAC
// included), scalar, budget path and configure(), on problems generated
// beforehand.
#include <didslam/validation.hpp>
#include <doctest/doctest.h>

#include <vector>

#include "support/alloc_counter.hpp"
#include "validation/validation_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

BatchValidator<ConfigF> gValidatorF;
BatchValidator<ConfigD> gValidatorD;

inline void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

}  // namespace

TEST_CASE("the counter sees allocations in this binary (control)") {
  const unsigned long before = allocationCount();
  std::vector<int>* v = new std::vector<int>(100);
  escape(v);
  delete v;
  CHECK(allocationCount() - before >= 2);
}

TEST_CASE("validators allocate nothing") {
  // Problems first (Eigen, heap), outside the measured region.
  ProblemRng rng(123);
  std::vector<GeneratedProblem> problems;
  std::vector<Eigen::MatrixXf> Sf;
  std::vector<Eigen::VectorXf> gf;
  for (int i = 0; i < 40; ++i) {
    GeneratorOptions go;
    go.outlier_min_sigma = 3.0;
    problems.push_back(generateProblem(rng, 1 + (i * 7) % 64, i % 6, go));
    Sf.push_back(problems.back().S.cast<float>());
    gf.push_back(problems.back().g.cast<float>());
  }
  ValidationOptions tight;  // budgets small enough to take the flagged paths
  tight.max_rejected = 1;
  tight.hypothesis_budget = 10;
  tight.node_budget = 20;
  tight.one_point_max_hypotheses = 1;
  ValidationOptions wide;
  wide.confidence = 0.99;
  const ValidationMethod methods[] = {ValidationMethod::kNone, ValidationMethod::kIndividual,
                                      ValidationMethod::kHohct, ValidationMethod::kJcbb,
                                      ValidationMethod::kOnePointRansac};
  std::uint8_t accepted[ConfigD::kMaxPairs];
  ValidationResult<float> rf;
  ValidationResult<double> rd;
  int calls = 0, flagged = 0, failures = 0;

  const unsigned long before = allocationCount();
  for (const ValidationOptions& o : {ValidationOptions{}, tight, wide}) {
    failures += ok(gValidatorF.configure(o)) ? 0 : 1;
    failures += ok(gValidatorD.configure(o)) ? 0 : 1;
    for (size_t i = 0; i < problems.size(); ++i) {
      for (ValidationMethod method : methods) {
        failures += ok(gValidatorD.validate(method, viewOf(problems[i].S), problems[i].g.data(),
                                            accepted, &rd))
                        ? 0
                        : 1;
        flagged += rd.budget_hit ? 1 : 0;
        failures += ok(gValidatorF.validate(method, viewOf(Sf[i]), gf[i].data(), accepted, &rf))
                        ? 0
                        : 1;
        flagged += rf.budget_hit ? 1 : 0;
        calls += 2;
      }
    }
  }
  const unsigned long allocations = allocationCount() - before;

  CHECK(allocations == 0);
  CHECK(failures == 0);
  CHECK(calls == 3 * 40 * 5 * 2);
  CHECK(flagged > 0);  // the greedy and best-so-far paths were measured too
}
