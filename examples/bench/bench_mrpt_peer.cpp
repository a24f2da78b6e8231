// didslam_bench_mrpt_peer: didslam's validators against MRPT's JCBB
// (mrpt::slam::data_association_full_covariance with assocJCBB, MRPT 2.5 from
// Debian's libmrpt-slam-dev), the timing peer of issue 14's target "the
// default validator against MRPT's JCBB on the same problems at m = 20:
// >= 50x at the median, >= 100x at the worst". A benchmark program, not a
// test: it prints figures and checks nothing by timing. Built only when CMake
// finds mrpt-slam.
//
// The problems are didslam_bench_validation --mix's, the same draw from the
// same seed (validation_bench_util.hpp): N problems at m = M pairs, planted r
// uniform in 0..RMAX, outliers of 8..20 sigma. didslam validates the m given
// pairs from (S, g). MRPT solves an association problem, so it is given the
// equivalent one: prediction i at a grid point Y_i, the grid step (by default)
// 1000 times the largest standard deviation on S's diagonal (so no observation is
// individually compatible with another pair's prediction, and each
// observation's candidate is its own prediction only), observation i at
// Z_i = Y_i + g_i, and S itself as the predictions' full covariance (MRPT's
// API has no separate observation covariance; S already holds R). MRPT's D²
// of a set of pairs is then didslam's D² (Eq. 15). Its chi-square quantile is
// ValidationOptions::confidence (0.95), its metric Mahalanobis; it is timed
// with and without its KD-tree (the IC look-up), its inputs built once
// outside the timed calls.
//
// Every method is timed per problem as bench_validation times it (best of 5
// windows of >= 300 us of repeated calls). Printed per method: median, 90th
// and 99th percentile and worst time per call (us), the ratios MRPT/method of
// the medians and of the worsts, the smallest per-problem ratio, and the
// problems per r found (r = pairs not accepted). Then how often MRPT's
// accepted set (observation i associated with prediction i) equals each
// didslam method's, as information: MRPT is the timing peer, not the
// correctness reference (brute force and didslam's JCBB are). MRPT's JCBB
// applies no joint-compatibility gate: it keeps the most individually
// compatible pairings, ties broken by the joint D², so with one candidate
// per observation it accepts what individual compatibility accepts (under
// its own chi2inv, an approximation, printed beside didslam's quantile).
//
// Usage: didslam_bench_mrpt_peer [--float] [--mix M RMAX N] [--outliers MIN MAX]
// [--grid-step K] (defaults: --mix 20 2 1000, outliers 8 20 sigma, grid step
// 1000 sigma; --float runs didslam's validators in float, the engine's
// scalar; MRPT is double only). A small --grid-step (0: every prediction at
// the origin) makes MRPT's problem a real association one, with several
// individually compatible predictions per observation: a harder problem than
// didslam's, shown for information, not the comparison.
#include <didslam/validation.hpp>

#include <mrpt/math/CMatrixDynamic.h>
#include <mrpt/math/distributions.h>
#include <mrpt/slam/data_association.h>
#include <mrpt/version.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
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

constexpr ValidationMethod kMethods[] = {ValidationMethod::kOnePointRansac, ValidationMethod::kHohct,
                                         ValidationMethod::kJcbb, ValidationMethod::kIndividual};
constexpr int kMethodCount = int(sizeof(kMethods) / sizeof(kMethods[0]));
// MRPT's two ways of finding the individually compatible candidates.
constexpr bool kMrptKdTree[] = {true, false};
constexpr int kMrptCount = 2;
const char* const kMrptNames[] = {"mrpt_kd", "mrpt_nokd"};
// Grid step in units of the largest standard deviation on S's diagonal
// (--grid-step K; 0 puts every prediction at the origin).
double gGridStepSigmas = 1000.0;

// Times and answers of one method over the problems.
struct Column {
  std::vector<double> us;
  std::vector<int> r;                        // pairs not accepted
  std::vector<std::vector<std::uint8_t>> accepted;
};

/// MRPT's form of one problem: predictions on a grid, observations offset by g.
struct MrptProblem {
  mrpt::math::CMatrixDouble Z;  // m x 2 observations
  mrpt::math::CMatrixDouble Y;  // m x 2 predictions
  mrpt::math::CMatrixDouble C;  // 2m x 2m: S
};

MrptProblem toMrpt(const GeneratedProblem& gp) {
  const int m = gp.m;
  MrptProblem p;
  p.Z.setSize(m, 2);
  p.Y.setSize(m, 2);
  p.C.setSize(2 * m, 2 * m);
  double maxVar = 0.0;
  for (int i = 0; i < 2 * m; ++i) maxVar = std::max(maxVar, gp.S(i, i));
  const double step = gGridStepSigmas * std::sqrt(maxVar);
  const int cols = int(std::ceil(std::sqrt(double(m))));
  for (int i = 0; i < m; ++i) {
    p.Y(i, 0) = step * double(i % cols);
    p.Y(i, 1) = step * double(i / cols);
    p.Z(i, 0) = p.Y(i, 0) + gp.g(2 * i);
    p.Z(i, 1) = p.Y(i, 1) + gp.g(2 * i + 1);
  }
  for (int r = 0; r < 2 * m; ++r)
    for (int c = 0; c < 2 * m; ++c) p.C(r, c) = gp.S(r, c);
  return p;
}

double ratio(double num, double den) { return den > 0.0 ? num / den : 0.0; }

// Problems on which two methods accepted the same set.
int countEqual(const Column& a, const Column& b) {
  int n = 0;
  for (size_t p = 0; p < a.accepted.size(); ++p) n += a.accepted[p] == b.accepted[p] ? 1 : 0;
  return n;
}

// MRPT, with and without its KD-tree, on problem p: appends to cols[k];
// nodes and cross (observations paired with another pair's prediction) from
// the KD-tree run. False when MRPT throws.
bool timeMrpt(const MrptProblem& mp, int m, double confidence, int p, Column* cols,
              std::vector<double>* nodes, int* cross) {
  for (int k = 0; k < kMrptCount; ++k) {
    mrpt::slam::TDataAssociationResults res;
    const double us = bench::bestOfWindowsUs(
        [&] {
          try {
            mrpt::slam::data_association_full_covariance(mp.Z, mp.Y, mp.C, res,
                                                         mrpt::slam::assocJCBB,
                                                         mrpt::slam::metricMaha, confidence,
                                                         kMrptKdTree[k]);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "MRPT: %s\n", e.what());
            return false;
          }
          return true;
        },
        0);
    if (us < 0.0) {
      std::fprintf(stderr, "didslam_bench_mrpt_peer: %s failed on problem %d\n", kMrptNames[k], p);
      return false;
    }
    std::vector<std::uint8_t> mine(m, 0);
    int acceptedCount = 0;
    for (const auto& [obs, pred] : res.associations) {
      if (obs == pred) {
        mine[obs] = 1;
        ++acceptedCount;
      } else if (k == 0) {
        ++*cross;
      }
    }
    cols[k].us.push_back(us);
    cols[k].r.push_back(m - acceptedCount);
    cols[k].accepted.push_back(std::move(mine));
    if (k == 0) nodes->push_back(double(res.nNodesExploredInJCBB));
  }
  return true;
}

// Times, the ratios MRPT / method, r found.
void printTimes(const Column* didslamCols, const Column* mrptCols) {
  std::printf("\n%-10s | %8s %8s %8s %8s | %-21s | %-21s | %s\n", "method", "median", "p90", "p99",
              "worst", "mrpt_kd/: med wst min", "mrpt_nokd/: med wst min",
              "problems with r = 0/1/2/3/4+");
  auto printRow = [&](const char* name, const Column& c) {
    const double med = quantile(c.us, 0.5), worst = quantile(c.us, 1.0);
    double minRatio[kMrptCount];
    for (int k = 0; k < kMrptCount; ++k) {
      minRatio[k] = 1e300;
      for (size_t p = 0; p < c.us.size(); ++p)
        minRatio[k] = std::min(minRatio[k], ratio(mrptCols[k].us[p], c.us[p]));
    }
    int hist[5] = {};
    for (int r : c.r) ++hist[std::min(r, 4)];
    std::printf("%-10s | %8.2f %8.2f %8.2f %8.2f | %6.1f %6.1f %6.1f | %6.1f %6.1f %6.1f | "
                "%d/%d/%d/%d/%d\n",
                name, med, quantile(c.us, 0.9), quantile(c.us, 0.99), worst,
                ratio(quantile(mrptCols[0].us, 0.5), med),
                ratio(quantile(mrptCols[0].us, 1.0), worst), minRatio[0],
                ratio(quantile(mrptCols[1].us, 0.5), med),
                ratio(quantile(mrptCols[1].us, 1.0), worst), minRatio[1], hist[0], hist[1],
                hist[2], hist[3], hist[4]);
  };
  for (int k = 0; k < kMethodCount; ++k) printRow(toString(kMethods[k]), didslamCols[k]);
  for (int k = 0; k < kMrptCount; ++k) printRow(kMrptNames[k], mrptCols[k]);
  std::printf("(med, wst: ratio of the medians, of the worsts; min: the smallest per-problem "
              "ratio)\n");
}

// How often the accepted sets agree (kMethods: onepoint, hohct, jcbb, ic).
void printAgreement(const Column* didslamCols, const Column* mrptCols, int problems,
                    const std::vector<double>& mrptNodes, int crossAssociations) {
  std::printf("\naccepted set equal to MRPT's (problems of %d):", problems);
  for (int k = 0; k < kMethodCount; ++k)
    std::printf("%s %s %d (kd) %d (nokd)", k ? "," : "", toString(kMethods[k]),
                countEqual(didslamCols[k], mrptCols[0]), countEqual(didslamCols[k], mrptCols[1]));
  std::printf("; mrpt_kd = mrpt_nokd %d\n", countEqual(mrptCols[0], mrptCols[1]));
  std::printf("hohct = jcbb (didslam) %d, onepoint = hohct %d, onepoint = jcbb %d\n",
              countEqual(didslamCols[1], didslamCols[2]), countEqual(didslamCols[0], didslamCols[1]),
              countEqual(didslamCols[0], didslamCols[2]));
  std::printf("MRPT: observations paired with another pair's prediction %d; JCBB nodes explored "
              "median %.0f, worst %.0f\n",
              crossAssociations, quantile(mrptNodes, 0.5), quantile(mrptNodes, 1.0));
}

template <typename ConfigT>
int run(int m, int rMax, int problems, const GeneratorOptions& go) {
  using Scalar = typename ConfigT::Scalar;
  auto v = std::make_unique<BatchValidator<ConfigT>>();  // large: not on the stack
  const ValidationOptions& o = v->options();
  std::printf("didslam_bench_mrpt_peer: m=%d planted r uniform in 0..%d, %d problems (the seeds of "
              "didslam_bench_validation --mix %d %d %d), didslam scalar=%s, MRPT %d.%d.%d double\n",
              m, rMax, problems, m, rMax, problems, sizeof(Scalar) == 8 ? "double" : "float",
              (MRPT_VERSION >> 8) & 0xf, (MRPT_VERSION >> 4) & 0xf, MRPT_VERSION & 0xf);
  std::printf("tau=%.2f r_max=%d outliers=%.1f..%.1f sigma; chi2(2, tau): didslam %.6f, MRPT "
              "chi2inv %.6f; MRPT: assocJCBB, metricMaha, grid step %g x the largest sigma\n",
              o.confidence, o.max_rejected, go.outlier_min_sigma, go.outlier_max_sigma,
              double(v->threshold(2)), mrpt::math::chi2inv(o.confidence, 2), gGridStepSigmas);

  Column didslamCols[kMethodCount], mrptCols[kMrptCount];
  std::vector<double> mrptNodes;
  int crossAssociations = 0;
  ProblemRng rng(bench::mixSeed(m, rMax));
  std::uint8_t accepted[ConfigT::kMaxPairs];
  for (int p = 0; p < problems; ++p) {
    const GeneratedProblem gp = bench::drawMixProblem(rng, m, rMax, go);
    const Eigen::Matrix<Scalar, -1, -1> S = gp.S.cast<Scalar>();
    const Eigen::Matrix<Scalar, -1, 1> g = gp.g.cast<Scalar>();
    const ConstMatrixView<Scalar> view(S.data(), int(S.rows()), int(S.cols()), int(S.rows()));
    for (int k = 0; k < kMethodCount; ++k) {
      ValidationResult<Scalar> res;
      const double us = bench::bestOfWindowsUs(
          [&] { return ok(v->validate(kMethods[k], view, g.data(), accepted, &res)); }, 0);
      if (us < 0.0) {
        std::fprintf(stderr, "didslam_bench_mrpt_peer: %s failed on problem %d\n",
                     toString(kMethods[k]), p);
        return 1;
      }
      didslamCols[k].us.push_back(us);
      didslamCols[k].r.push_back(res.r);
      didslamCols[k].accepted.emplace_back(accepted, accepted + m);
    }
    if (!timeMrpt(toMrpt(gp), m, o.confidence, p, mrptCols, &mrptNodes, &crossAssociations))
      return 1;
  }
  printTimes(didslamCols, mrptCols);
  printAgreement(didslamCols, mrptCols, problems, mrptNodes, crossAssociations);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool useFloat = false;
  int m = 20, rMax = 2, problems = 1000;
  GeneratorOptions go;
  go.outlier_min_sigma = 8.0;  // bench_validation's defaults
  go.outlier_max_sigma = 20.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--float") == 0) {
      useFloat = true;
    } else if (std::strcmp(argv[i], "--mix") == 0 && i + 3 < argc) {
      m = std::atoi(argv[++i]);
      rMax = std::atoi(argv[++i]);
      problems = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--grid-step") == 0 && i + 1 < argc) {
      gGridStepSigmas = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--outliers") == 0 && i + 2 < argc) {
      go.outlier_min_sigma = std::atof(argv[++i]);
      go.outlier_max_sigma = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: didslam_bench_mrpt_peer [--float] [--mix M RMAX N] "
                   "[--outliers MIN MAX] [--grid-step K]\n");
      return 2;
    }
  }
  if (m < 1 || m > ConfigD::kMaxPairs || rMax < 0 || rMax > m || problems < 1) {
    std::fprintf(stderr, "didslam_bench_mrpt_peer: needs 1 <= M <= %d, 0 <= RMAX <= M, N >= 1\n",
                 ConfigD::kMaxPairs);
    return 2;
  }
  return useFloat ? run<ConfigF>(m, rMax, problems, go) : run<ConfigD>(m, rMax, problems, go);
}
