// didslam_bench_validation: HOHCT against JCBB and the baselines on seeded
// EKF-like association problems (SPEC §5; issue 3). A benchmark program, not
// a test: it prints figures and checks nothing by timing.
//
// For m in {10, 20, 30, 40, 60} and planted r in {0, 1, 2, 3} it generates
// N problems (S with a shared correlated pose part plus per-pair noise;
// outliers of 8..20 sigma), times every method on each (best of 5 windows of
// >= 300 us of repeated calls), and prints per cell the median time per
// call, the median hypotheses (HOHCT) / nodes (JCBB) evaluated, the
// JCBB/HOHCT ratio of the median times, and the leaf counts beside the
// paper's Eq. 16 (HOHCT, sum_{i=1}^{r} C(m, i)) and Eq. 17 (JCBB,
// 2^m - sum_{i=1}^{r} 2^(m-i)), both evaluated at the planted r.
//
// Usage: didslam_bench_validation [--float] [--problems N] [--cell M R]
// [--reps N] [--outliers MIN MAX] (outlier offsets in sigma, default 8 20; --cell runs the one cell m = M, r = R, e.g. under valgrind --tool=callgrind with --reps, which
// makes every method run exactly N times per problem).
//
// --mix M RMAX N (issue 14's target): N problems at m = M, each with a planted
// r drawn uniformly from 0..RMAX, timed the same way; prints per method the
// median, 90th, 99th percentile and worst time per call, the problems per r
// found and the worst problem's r. The worst is a per-problem best of five
// windows, so it is the problem's cost, not a preemption.
#include <didslam/validation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

// The problem generator (shared with the tests), the mix's draw and the timing.
#include "validation_bench_util.hpp"

using namespace didslam;
using didslam::bench::quantile;
using didslam::test::GeneratedProblem;
using didslam::test::GeneratorOptions;
using didslam::test::ProblemRng;

namespace {

int gFixedReps = 0;  // --reps N: exactly N calls per problem and method
double gOutlierMin = 8.0, gOutlierMax = 20.0;  // --outliers MIN MAX, in sigma

struct Sample {
  double us = 0.0;
  double evaluated = 0.0;
  double leaves = 0.0;
  int r = 0;
  bool budget_hit = false;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

template <typename ConfigT>
Sample timeOne(BatchValidator<ConfigT>& v, ValidationMethod method,
               const Eigen::Matrix<typename ConfigT::Scalar, -1, -1>& S,
               const Eigen::Matrix<typename ConfigT::Scalar, -1, 1>& g) {
  using Scalar = typename ConfigT::Scalar;
  const ConstMatrixView<Scalar> view(S.data(), int(S.rows()), int(S.cols()), int(S.rows()));
  std::uint8_t accepted[ConfigT::kMaxPairs];
  ValidationResult<Scalar> res;
  Sample s;
  s.us = bench::bestOfWindowsUs(
      [&] { return ok(v.validate(method, view, g.data(), accepted, &res)); }, gFixedReps);
  if (s.us < 0.0) {
    std::fprintf(stderr, "validation failed\n");
    std::exit(1);
  }
  s.evaluated = double(res.evaluated);
  s.leaves = double(res.leaves);
  s.r = res.r;
  s.budget_hit = res.budget_hit;
  return s;
}

double eq16(int m, int r) {
  double sum = 0.0, c = 1.0;
  for (int i = 1; i <= r; ++i) {
    c = c * (m - i + 1) / i;
    sum += c;
  }
  return sum;
}

double eq17(int m, int r) {
  double sum = 0.0;
  for (int i = 1; i <= r; ++i) sum += std::ldexp(1.0, m - i);
  return std::ldexp(1.0, m) - sum;
}

template <typename ConfigT>
void runTable(int problems, int onlyM, int onlyR) {
  using Scalar = typename ConfigT::Scalar;
  auto v = std::make_unique<BatchValidator<ConfigT>>();  // ~130 KiB: not on the stack
  const ValidationOptions& o = v->options();
  std::printf(
      "scalar=%s tau=%.2f r_max=%d hypothesis_budget=%lld node_budget=%lld problems/cell=%d "
      "outliers=%.1f..%.1f sigma\n",
      sizeof(Scalar) == 8 ? "double" : "float", o.confidence, o.max_rejected,
      static_cast<long long>(o.hypothesis_budget), static_cast<long long>(o.node_budget), problems,
      gOutlierMin, gOutlierMax);
  std::printf("sizeof(BatchValidator) = %zu bytes (M_max = %d)\n", sizeof(BatchValidator<ConfigT>),
              ConfigT::kMaxPairs);
  std::printf("%3s %2s | %9s %8s | %9s %8s | %7s %7s | %7s | %6s | %9s %9s | %9s %9s | %4s %5s\n",
              "m", "r", "hohct_us", "hyp", "jcbb_us", "nodes", "ic_us", "none_us", "jc/ho",
              "r_hoh", "hoh_leaf", "Eq16", "jcbb_leaf", "Eq17", "cutH", "cutJ");
  const ValidationMethod methods[] = {ValidationMethod::kHohct, ValidationMethod::kJcbb,
                                      ValidationMethod::kIndividual, ValidationMethod::kNone};
  for (int m : {10, 20, 30, 40, 60}) {
    for (int r = 0; r <= 3; ++r) {
      if (onlyM >= 0 && (m != onlyM || r != onlyR)) continue;
      ProblemRng rng(1000u * m + r);
      GeneratorOptions go;
      go.outlier_min_sigma = gOutlierMin;
      go.outlier_max_sigma = gOutlierMax;
      std::vector<double> us[4], ev[4], lf[4], rh;
      int cut[4] = {};
      for (int p = 0; p < problems; ++p) {
        const GeneratedProblem gp = test::generateProblem(rng, m, r, go);
        const Eigen::Matrix<Scalar, -1, -1> S = gp.S.cast<Scalar>();
        const Eigen::Matrix<Scalar, -1, 1> g = gp.g.cast<Scalar>();
        for (int k = 0; k < 4; ++k) {
          const Sample s = timeOne(*v, methods[k], S, g);
          us[k].push_back(s.us);
          ev[k].push_back(s.evaluated);
          lf[k].push_back(s.leaves);
          cut[k] += s.budget_hit ? 1 : 0;
          if (k == 0) rh.push_back(s.r);
        }
      }
      const double tH = median(us[0]), tJ = median(us[1]);
      std::printf(
          "%3d %2d | %9.2f %8.0f | %9.2f %8.0f | %7.2f %7.2f | %7.1f | %6.1f | %9.0f %9.0f | "
          "%9.0f %9.3g | %4d %5d\n",
          m, r, tH, median(ev[0]), tJ, median(ev[1]), median(us[2]), median(us[3]), tJ / tH,
          median(rh), median(lf[0]), eq16(m, r), median(lf[1]), eq17(m, r), cut[0], cut[1]);
      std::fflush(stdout);
    }
  }
}

template <typename ConfigT>
void runMix(int m, int rMax, int problems) {
  using Scalar = typename ConfigT::Scalar;
  auto v = std::make_unique<BatchValidator<ConfigT>>();
  const ValidationOptions& o = v->options();
  std::printf("mix: m=%d planted r uniform in 0..%d, %d problems, scalar=%s tau=%.2f r_max=%d "
              "outliers=%.1f..%.1f sigma\n",
              m, rMax, problems, sizeof(Scalar) == 8 ? "double" : "float", o.confidence,
              o.max_rejected, gOutlierMin, gOutlierMax);
  const ValidationMethod methods[] = {ValidationMethod::kHohct, ValidationMethod::kOnePointRansac,
                                      ValidationMethod::kJcbb};
  constexpr int kMethods = 3;
  ProblemRng rng(bench::mixSeed(m, rMax));
  GeneratorOptions go;
  go.outlier_min_sigma = gOutlierMin;
  go.outlier_max_sigma = gOutlierMax;
  std::vector<double> us[kMethods];
  std::vector<int> found[kMethods];
  int cut[kMethods] = {};
  for (int p = 0; p < problems; ++p) {
    const GeneratedProblem gp = bench::drawMixProblem(rng, m, rMax, go);
    const Eigen::Matrix<Scalar, -1, -1> S = gp.S.cast<Scalar>();
    const Eigen::Matrix<Scalar, -1, 1> g = gp.g.cast<Scalar>();
    for (int k = 0; k < kMethods; ++k) {
      const Sample s = timeOne(*v, methods[k], S, g);
      us[k].push_back(s.us);
      found[k].push_back(s.r);
      cut[k] += s.budget_hit ? 1 : 0;
    }
  }
  std::printf("%-9s | %8s %8s %8s %8s | %-27s | %s\n", "method", "median", "p90", "p99", "worst",
              "problems with r = 0/1/2/3/4+", "worst's r, cut");
  for (int k = 0; k < kMethods; ++k) {
    int hist[5] = {};
    for (int r : found[k]) ++hist[std::min(r, 4)];
    const size_t w = size_t(std::max_element(us[k].begin(), us[k].end()) - us[k].begin());
    char h[64];
    std::snprintf(h, sizeof h, "%d/%d/%d/%d/%d", hist[0], hist[1], hist[2], hist[3], hist[4]);
    std::printf("%-9s | %8.2f %8.2f %8.2f %8.2f | %-27s | r=%d, %d cut\n", toString(methods[k]),
                quantile(us[k], 0.5), quantile(us[k], 0.9), quantile(us[k], 0.99), us[k][w], h,
                found[k][w], cut[k]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool useFloat = false;
  int problems = 31;
  int onlyM = -1, onlyR = -1;
  int mixM = 0, mixR = 0, mixN = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--float") == 0) {
      useFloat = true;
    } else if (std::strcmp(argv[i], "--problems") == 0 && i + 1 < argc) {
      problems = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--outliers") == 0 && i + 2 < argc) {
      gOutlierMin = std::atof(argv[++i]);
      gOutlierMax = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
      gFixedReps = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--mix") == 0 && i + 3 < argc) {
      mixM = std::atoi(argv[++i]);
      mixR = std::atoi(argv[++i]);
      mixN = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--cell") == 0 && i + 2 < argc) {
      onlyM = std::atoi(argv[++i]);
      onlyR = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: didslam_bench_validation [--float] [--problems N] [--cell M R] "
                   "[--reps N] [--outliers MIN MAX] [--mix M RMAX N]\n");
      return 2;
    }
  }
  if (problems < 1) problems = 1;
  if (mixN > 0) {
    if (mixM < 1 || mixM > ConfigD::kMaxPairs || mixR < 0 || mixR > mixM) {
      std::fprintf(stderr,
                   "didslam_bench_validation: --mix needs 1 <= M <= %d and 0 <= RMAX <= M\n",
                   ConfigD::kMaxPairs);
      return 2;
    }
    if (useFloat)
      runMix<ConfigF>(mixM, mixR, mixN);
    else
      runMix<ConfigD>(mixM, mixR, mixN);
    return 0;
  }
  std::printf("didslam_bench_validation: median time per call (us) over seeded problems\n");
  std::printf("hyp = HOHCT hypotheses decided (1 + Eq.16 when exact), nodes = JCBB tree nodes;\n");
  std::printf("jc/ho = JCBB/HOHCT median-time ratio; r_hoh = median r found by HOHCT;\n");
  std::printf("leaf columns: measured (median) beside Eq. 16 / Eq. 17 at the planted r\n");
  std::printf("  (hoh_leaf: hypotheses whose D2 was computed; level 1's bound rules most out);\n");
  std::printf("cutH/cutJ = problems where a bound cut HOHCT (greedy) / JCBB (best so far).\n");
  if (useFloat)
    runTable<ConfigF>(problems, onlyM, onlyR);
  else
    runTable<ConfigD>(problems, onlyM, onlyR);
  return 0;
}
