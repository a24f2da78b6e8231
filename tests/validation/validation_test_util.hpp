// Test-side references for the validators: direct D² of a subset by an Eigen
// Cholesky of S restricted to it (Eq. 15, no downdate, no library code), and
// brute-force enumeration of the largest jointly compatible subset.
#pragma once

#include <didslam/validation.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "validation/problem_generator.hpp"

namespace didslam::test {

/// D² of the pairs whose bit (mask, bit j = pair j) is set, directly.
inline double directD2(const GeneratedProblem& p, std::uint64_t mask) {
  std::vector<int> rows;
  for (int j = 0; j < p.m; ++j)
    if (mask >> j & 1u) {
      rows.push_back(2 * j);
      rows.push_back(2 * j + 1);
    }
  const int k = int(rows.size());
  if (k == 0) return 0.0;
  Eigen::MatrixXd Skk(k, k);
  Eigen::VectorXd gk(k);
  for (int a = 0; a < k; ++a) {
    gk(a) = p.g(rows[a]);
    for (int b = 0; b < k; ++b) Skk(a, b) = p.S(rows[a], rows[b]);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(Skk);
  return gk.dot(llt.solve(gk));
}

inline std::uint64_t maskOf(const std::uint8_t* accepted, int m) {
  std::uint64_t mask = 0;
  for (int j = 0; j < m; ++j)
    if (accepted[j]) mask |= std::uint64_t(1) << j;
  return mask;
}

inline int popcount(std::uint64_t x) {
  int c = 0;
  for (; x; x &= x - 1) ++c;
  return c;
}

struct BruteForce {
  std::uint64_t mask = 0;
  int count = 0;
  double d2 = 0.0;
};

/// The largest jointly compatible subset, ties by smallest D², by
/// enumerating every subset (m <= 20) with its direct D², size by size from
/// the largest: the first size with a compatible subset holds the answer.
/// `threshold(d)` gives chi2(d). Also returns how many subsets it evaluated.
template <typename ThresholdFn>
BruteForce bruteForce(const GeneratedProblem& p, ThresholdFn threshold) {
  const std::uint64_t all = std::uint64_t(1) << p.m;
  for (int c = p.m; c > 0; --c) {
    BruteForce best;
    bool found = false;
    for (std::uint64_t mask = 0; mask < all; ++mask) {
      if (popcount(mask) != c) continue;
      const double d2 = directD2(p, mask);
      if (!(d2 <= threshold(2 * c))) continue;
      if (!found || d2 < best.d2) {
        best.mask = mask;
        best.count = c;
        best.d2 = d2;
        found = true;
      }
    }
    if (found) return best;
  }
  return BruteForce{};  // only the empty set is compatible
}

template <typename S>
ConstMatrixView<S> viewOf(const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>& A) {
  return ConstMatrixView<S>(A.data(), int(A.rows()), int(A.cols()), int(A.rows()));
}

}  // namespace didslam::test
