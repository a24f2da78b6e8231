// Seeded association problems built the way EKF SLAM builds them (SPEC §5):
// S = H_pose P_pose H_pose^T (shared, correlated through the camera pose)
//   + per-pair feature part H_i P_i H_i^T + R_uv,
// g ~ N(0, S), then planted outliers: pair j gets an offset of k sigma along a
// random direction, k drawn per outlier. Used by the tests and by
// didslam_bench_validation. Header-only, test/bench side (heap allowed).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace didslam::test {

/// Portable uniform and normal draws from mt19937_64 bits (std::normal_distribution
/// differs between standard libraries; this does not).
class ProblemRng {
 public:
  explicit ProblemRng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return double(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniformInt(int lo, int hi) {  // inclusive
    return lo + int(engine_() % std::uint64_t(hi - lo + 1));
  }
  double normal() {  // Box–Muller
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double rad = std::sqrt(-2.0 * std::log(u1));
    spare_ = rad * std::sin(6.283185307179586 * u2);
    have_spare_ = true;
    return rad * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

struct GeneratedProblem {
  int m = 0;
  Eigen::VectorXd g;         // 2m
  Eigen::MatrixXd S;         // 2m x 2m, symmetric positive definite
  std::vector<int> outliers; // planted
};

struct GeneratorOptions {
  double outlier_min_sigma = 1.0;   // offsets from k sigma ...
  double outlier_max_sigma = 30.0;  // ... to this
  double pose_scale = 1.0;         // scales the shared pose uncertainty
};

/// One problem with m pairs and `outlierCount` planted outliers.
inline GeneratedProblem generateProblem(ProblemRng& rng, int m, int outlierCount,
                                        const GeneratorOptions& opt = {}) {
  GeneratedProblem p;
  p.m = m;
  const int n = 2 * m;
  // Camera pose covariance (position m, orientation rad) with correlation.
  Eigen::Matrix<double, 6, 6> Apose;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) Apose(r, c) = rng.normal();
  Eigen::Matrix<double, 6, 1> sig;
  sig << 0.01, 0.01, 0.01, 0.004, 0.004, 0.004;
  sig *= opt.pose_scale;
  Eigen::Matrix<double, 6, 6> Ppose = sig.asDiagonal() * (Apose * Apose.transpose() / 6.0 +
                                                           0.2 * Eigen::Matrix<double, 6, 6>::Identity()) *
                                      sig.asDiagonal();
  // Pose Jacobians of a pinhole with f = 500 px at depth 1..6 m.
  Eigen::MatrixXd Hpose(n, 6);
  for (int j = 0; j < m; ++j) {
    const double z = rng.uniform(1.0, 6.0);
    const double x = rng.uniform(-0.5, 0.5), y = rng.uniform(-0.4, 0.4);
    const double f = 500.0;
    // d(u,v)/d(r_WC) ~ -f/z [1 0 -x; 0 1 -y] R, d/d(theta) ~ f [x y, -(1+x²), y; ...].
    Hpose.row(2 * j) << -f / z, 0.0, f * x / z, f * x * y, -f * (1 + x * x), f * y;
    Hpose.row(2 * j + 1) << 0.0, -f / z, f * y / z, f * (1 + y * y), -f * x * y, -f * x;
    for (int c = 0; c < 6; ++c) {  // not exactly a pinhole: some spread
      Hpose(2 * j, c) *= rng.uniform(0.8, 1.2);
      Hpose(2 * j + 1, c) *= rng.uniform(0.8, 1.2);
    }
  }
  p.S = Hpose * Ppose * Hpose.transpose();
  for (int j = 0; j < m; ++j) {
    // Feature part: a random 2x2 SPD block of 0.3..3 px, plus R_uv = 1 px².
    Eigen::Matrix2d B;
    B << rng.normal(), rng.normal(), rng.normal(), rng.normal();
    const double s = rng.uniform(0.3, 3.0);
    Eigen::Matrix2d F = s * s * (B * B.transpose() / 2.0 + 0.1 * Eigen::Matrix2d::Identity());
    p.S.block<2, 2>(2 * j, 2 * j) += F + Eigen::Matrix2d::Identity();
  }
  p.S = 0.5 * (p.S + p.S.transpose()).eval();
  Eigen::LLT<Eigen::MatrixXd> llt(p.S);
  Eigen::VectorXd xi(n);
  for (int i = 0; i < n; ++i) xi(i) = rng.normal();
  p.g = llt.matrixL() * xi;
  // Planted outliers at distinct random pairs.
  std::vector<int> order(m);
  for (int j = 0; j < m; ++j) order[j] = j;
  for (int j = m - 1; j > 0; --j) std::swap(order[j], order[rng.uniformInt(0, j)]);
  if (outlierCount > m) outlierCount = m;
  for (int o = 0; o < outlierCount; ++o) {
    const int j = order[o];
    p.outliers.push_back(j);
    const double k = rng.uniform(opt.outlier_min_sigma, opt.outlier_max_sigma);
    const double a = rng.uniform(0.0, 6.283185307179586);
    const double sa = p.S(2 * j, 2 * j), sb = p.S(2 * j + 1, 2 * j), sc = p.S(2 * j + 1, 2 * j + 1);
    const double lambdaMax = 0.5 * (sa + sc) + std::sqrt(0.25 * (sa - sc) * (sa - sc) + sb * sb);
    const double sigma = std::sqrt(lambdaMax);  // largest axis of the pair's ellipse
    p.g(2 * j) += k * sigma * std::cos(a);
    p.g(2 * j + 1) += k * sigma * std::sin(a);
  }
  return p;
}

}  // namespace didslam::test
