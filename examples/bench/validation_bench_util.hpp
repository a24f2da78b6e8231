// What didslam_bench_validation's --mix and didslam_bench_mrpt_peer share, so
// that both time the same problems the same way: the seeded draw of a mix
// problem (m pairs, planted r uniform in 0..r_max) and the best-of-windows
// timing of one problem. Bench side (heap allowed).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

// The problem generator is shared with the tests (test-side code, heap allowed).
#include "../../tests/validation/problem_generator.hpp"

namespace didslam::bench {

/// The seed of the mix at m pairs and planted r in 0..rMax.
inline std::uint64_t mixSeed(int m, int rMax) { return 777u * unsigned(m) + unsigned(rMax); }

/// The next mix problem from `rng` (seeded with mixSeed): its planted r drawn
/// uniformly from 0..rMax, then the problem itself.
inline test::GeneratedProblem drawMixProblem(test::ProblemRng& rng, int m, int rMax,
                                             const test::GeneratorOptions& options) {
  const int planted = rng.uniformInt(0, rMax);
  return test::generateProblem(rng, m, planted, options);
}

/// Time per call of `call` (returns false on failure) in microseconds: the
/// best of kWindows windows of >= 300 us of repeated calls (at most 100000 a
/// window), or one window of exactly fixedReps calls when fixedReps > 0 (for
/// instruction counting). The minimum resists other processes on a shared
/// machine better than the mean. Returns a negative time if a call failed.
template <typename Call>
double bestOfWindowsUs(Call&& call, int fixedReps) {
  using Clock = std::chrono::steady_clock;
  constexpr int kWindows = 5;
  double best = 1e300;
  for (int w = 0; w < (fixedReps > 0 ? 1 : kWindows); ++w) {
    int reps = 0;
    const auto start = Clock::now();
    double elapsed = 0.0;
    do {
      if (!call()) return -1.0;
      ++reps;
      elapsed = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    } while (fixedReps > 0 ? reps < fixedReps : (elapsed < 300.0 && reps < 100000));
    best = std::min(best, elapsed / reps);
  }
  return best;
}

/// The q-quantile of v by nearest rank (q = 1: the worst).
inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = size_t(q * double(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace didslam::bench
