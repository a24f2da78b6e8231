// Central differences: the independent reference every analytic Jacobian is
// tested against (STYLE 12).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace didslam::test {

/// J(:, k) = (f(x + h e_k) - f(x - h e_k)) / 2h, with h scaled to |x_k|.
template <int M, int N, typename S, typename F>
Eigen::Matrix<S, M, N> centralDifference(F&& f, const Eigen::Matrix<S, N, 1>& x, S h) {
  Eigen::Matrix<S, M, N> J;
  for (int k = 0; k < N; ++k) {
    const S step = h * std::max(S(1), std::fabs(x(k)));
    Eigen::Matrix<S, N, 1> xp = x, xm = x;
    xp(k) += step;
    xm(k) -= step;
    const Eigen::Matrix<S, M, 1> fp = f(xp);
    const Eigen::Matrix<S, M, 1> fm = f(xm);
    J.col(k) = (fp - fm) / (xp(k) - xm(k));
  }
  return J;
}

/// Step and tolerance of a central difference in scalar S: the step near
/// eps^(1/3) balances truncation against rounding.
template <typename S> struct DiffTolerance;
template <> struct DiffTolerance<double> {
  static constexpr double kStep = 1e-6;
  static constexpr double kTol = 1e-6;
};
template <> struct DiffTolerance<float> {
  static constexpr float kStep = 2e-3f;
  static constexpr float kTol = 2e-3f;
};

/// max |A - B| relative to max(1, max |B|).
template <typename A, typename B>
double relativeError(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const double scale = std::max(1.0, double(b.cwiseAbs().maxCoeff()));
  return double((a - b).cwiseAbs().maxCoeff()) / scale;
}

}  // namespace didslam::test
