// didslam_bench_recorded_problems: every validator on association problems
// recorded from real runs (`didslam run --dump-problems`, the `didslam
// validate` format), against brute-force enumeration where m <= 14 and
// against JCBB above (SPEC §5; issue 14, item 4). A benchmark program, not a
// test: it prints figures and checks nothing by timing.
//
// Per method, reference and r of the reference (0, 1, 2, 3 or more rejected), it
// prints how many problems, in how many the accepted set is the reference's
// exactly, and the median and worst time per call in microseconds (each the
// best of 3 windows of repeated calls lasting >= 100 us). The validators are
// the double BatchValidator with the default ValidationOptions, as `didslam
// validate` runs them; the engine validates in its own scalar.
//
// Usage: didslam_bench_recorded_problems FILE...
// examples/scripts/association_benchmark.sh records the problems and runs it.
#include <didslam/validation.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../tool/association_problem.hpp"
// The brute-force reference is the tests' own (test-side code, heap allowed).
#include "../../tests/validation/validation_test_util.hpp"

using namespace didslam;

namespace {

constexpr int kBruteForceMaxPairs = 14;
constexpr ValidationMethod kMethods[] = {ValidationMethod::kOnePointRansac, ValidationMethod::kHohct,
                                         ValidationMethod::kJcbb, ValidationMethod::kIndividual};
constexpr int kMethodCount = int(sizeof(kMethods) / sizeof(kMethods[0]));
constexpr int kRBuckets = 4;               // r = 0, 1, 2, 3+
constexpr int kBuckets = 2 * kRBuckets;    // against brute force, then against JCBB

struct Cell {
  int count = 0;
  int agree = 0;
  std::vector<double> us;
};

// Best of 3 windows of at least 100 us of repeated calls: microseconds a call.
double timeCall(BatchValidator<ConfigD>& v, ValidationMethod method, const test::GeneratedProblem& p,
                std::uint8_t* accepted) {
  using Clock = std::chrono::steady_clock;
  const ConstMatrixView<double> S = test::viewOf(p.S);
  double best = 1e30;
  for (int w = 0; w < 3; ++w) {
    long calls = 0;
    const Clock::time_point t0 = Clock::now();
    double elapsed = 0;
    do {
      ValidationResult<double> res;
      if (v.validate(method, S, p.g.data(), accepted, &res) != Status::kOk) return -1;
      ++calls;
      elapsed = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    } while (elapsed < 100.0);
    best = std::min(best, elapsed / double(calls));
  }
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[(v.size() - 1) / 2];
}

bool readFile(const char* path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: didslam_bench_recorded_problems FILE...\n");
    return 2;
  }
  auto v = std::make_unique<BatchValidator<ConfigD>>();  // ~130 KiB: not on the stack
  if (v->configure(ValidationOptions{}) != Status::kOk) return 1;
  Cell cells[kMethodCount][kBuckets];
  int problems = 0, brute = 0, skipped = 0;
  for (int f = 1; f < argc; ++f) {
    std::string text;
    if (!readFile(argv[f], &text)) {
      std::fprintf(stderr, "%s: cannot read\n", argv[f]);
      return 2;
    }
    for (const tool::AssociationProblem& ap : tool::parseAssociationProblems(text, ConfigD::kMaxPairs)) {
      if (!ap.valid || ap.m < 1) {
        ++skipped;
        continue;
      }
      test::GeneratedProblem p;
      p.m = ap.m;
      p.g = Eigen::Map<const Eigen::VectorXd>(ap.g.data(), 2 * ap.m);
      p.S = Eigen::Map<const Eigen::MatrixXd>(ap.S.data(), 2 * ap.m, 2 * ap.m);
      // The reference: brute force where it is affordable, JCBB above.
      std::uint8_t ref[ConfigD::kMaxPairs];
      std::uint64_t ref_mask = 0;
      if (ap.m <= kBruteForceMaxPairs) {
        ref_mask = test::bruteForce(p, [&](int d) { return v->threshold(d); }).mask;
        ++brute;
      } else {
        ValidationResult<double> res;
        if (v->validate(ValidationMethod::kJcbb, test::viewOf(p.S), p.g.data(), ref, &res) !=
            Status::kOk) {
          ++skipped;
          continue;
        }
        ref_mask = test::maskOf(ref, ap.m);
      }
      const int r = ap.m - test::popcount(ref_mask);
      const int bucket = (ap.m <= kBruteForceMaxPairs ? 0 : kRBuckets) + std::min(r, kRBuckets - 1);
      ++problems;
      for (int k = 0; k < kMethodCount; ++k) {
        std::uint8_t accepted[ConfigD::kMaxPairs];
        const double us = timeCall(*v, kMethods[k], p, accepted);
        Cell& c = cells[k][bucket];
        ++c.count;
        if (us >= 0) {
          c.us.push_back(us);
          if (test::maskOf(accepted, ap.m) == ref_mask) ++c.agree;
        }
      }
    }
  }
  std::printf("%d problems (%d against brute force, m <= %d; the rest against JCBB), %d skipped\n",
              problems, brute, kBruteForceMaxPairs, skipped);
  std::printf("| method | reference | r (reference's) | problems | same set as the reference | median us | worst us |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < kMethodCount; ++k) {
    Cell all;
    for (int b = 0; b < kBuckets; ++b) {
      const Cell& c = cells[k][b];
      all.count += c.count;
      all.agree += c.agree;
      all.us.insert(all.us.end(), c.us.begin(), c.us.end());
      if (c.count == 0) continue;
      const int rb = b % kRBuckets;
      std::printf("| %s | %s | %s | %d | %d | %.2f | %.2f |\n", toString(kMethods[k]),
                  b < kRBuckets ? "brute force" : "jcbb",
                  rb == kRBuckets - 1 ? "3+" : std::to_string(rb).c_str(), c.count, c.agree,
                  median(c.us), c.us.empty() ? 0.0 : *std::max_element(c.us.begin(), c.us.end()));
    }
    std::printf("| %s | either | all | %d | %d | %.2f | %.2f |\n", toString(kMethods[k]), all.count, all.agree,
                median(all.us), all.us.empty() ? 0.0 : *std::max_element(all.us.begin(), all.us.end()));
  }
  return 0;
}
