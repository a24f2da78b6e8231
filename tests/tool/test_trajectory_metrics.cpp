// Trajectory evaluation (SPEC §13) against trajectories whose errors are
// known by construction: a ground truth moved by a known similarity, with
// and without a known perturbation, and time stamps shifted and dropped.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "trajectory_metrics.hpp"

using namespace didslam::tool;

namespace {

// A helix with a turning camera: non-planar, so every alignment is unique.
std::vector<StampedPose> helix(int n, double dt) {
  std::vector<StampedPose> out;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    p.t = 10.0 + i * dt;
    const double a = 0.05 * i;
    p.r_WC = Eigen::Vector3d(std::cos(a), std::sin(a), 0.02 * i);
    p.q_WC = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.3 * std::sin(a), Eigen::Vector3d::UnitX()));
    out.push_back(p);
  }
  return out;
}

// Applies x -> s R x + t to the positions and R to the orientations.
std::vector<StampedPose> transformed(const std::vector<StampedPose>& in, double s,
                                     const Eigen::Quaterniond& R, const Eigen::Vector3d& t) {
  std::vector<StampedPose> out = in;
  for (StampedPose& p : out) {
    p.r_WC = s * (R * p.r_WC) + t;
    p.q_WC = R * p.q_WC;
  }
  return out;
}

double pathLength(const std::vector<StampedPose>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i].r_WC - p[i - 1].r_WC).norm();
  return l;
}

const Eigen::Quaterniond kR(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
const Eigen::Vector3d kT(0.4, -1.2, 2.5);

}  // namespace

TEST_CASE("a rigidly moved trajectory: SE(3) and Sim(3) ATE vanish, raw ATE is the offset, RPE is zero") {
  const auto gt = helix(200, 0.05);
  const auto est = transformed(gt, 1.0, kR, kT);
  TrajectoryErrors e;
  std::string error;
  REQUIRE(evaluateTrajectory(gt, est, 0.001, 1.0, &e, &error));
  CHECK(e.associated == 200);
  CHECK(e.path_length_m == doctest::Approx(pathLength(gt)).epsilon(1e-12));
  CHECK(e.ate_se3_rmse_m < 1e-9);
  CHECK(e.ate_se3_max_m < 1e-9);
  CHECK(e.ate_sim3_rmse_m < 1e-9);
  CHECK(e.sim3_scale == doctest::Approx(1.0).epsilon(1e-9));
  // Raw ATE: the RMS distance between each gt point and its moved image.
  double sum = 0;
  for (std::size_t i = 0; i < gt.size(); ++i) sum += (est[i].r_WC - gt[i].r_WC).squaredNorm();
  CHECK(e.ate_raw_rmse_m == doctest::Approx(std::sqrt(sum / gt.size())).epsilon(1e-9));
  CHECK(e.ate_raw_rmse_m > 1.0);
  // Relative motions are unchanged by a rigid motion of the whole trajectory.
  CHECK(e.rpe_pairs == 180);  // poses 20 frames (1 s) apart: 200 - 20
  CHECK(e.rpe_trans_rmse_m < 1e-9);
  CHECK(e.rpe_rot_rmse_deg < 1e-6);
}

TEST_CASE("a scaled trajectory: Sim(3) recovers the scale, SE(3) keeps the scale error") {
  const auto gt = helix(200, 0.05);
  const auto est = transformed(gt, 0.8, kR, kT);
  TrajectoryErrors e;
  std::string error;
  REQUIRE(evaluateTrajectory(gt, est, 0.001, 1.0, &e, &error));
  // est = 0.8 R gt + t, so gt = (1/0.8) R^T (est - t): the scale is 1.25.
  CHECK(e.sim3_scale == doctest::Approx(1.25).epsilon(1e-9));
  CHECK(e.ate_sim3_rmse_m < 1e-9);
  CHECK(e.ate_se3_rmse_m > 0.05);
  // RPE sees the scale: translations between poses 1 s apart are 0.8 as long.
  CHECK(e.rpe_trans_rmse_m > 0.01);
  CHECK(e.rpe_rot_rmse_deg < 1e-6);
}

TEST_CASE("a known position perturbation: SE(3) ATE equals its RMS when it has zero mean and no rotation part") {
  const auto gt = helix(200, 0.05);
  auto est = transformed(gt, 1.0, kR, kT);
  // +-d along z of the moved frame, alternating: zero mean, so the best
  // alignment stays the true one up to O(d²/extent) and the RMSE is d.
  const double d = 0.01;
  const Eigen::Vector3d dz = kR * Eigen::Vector3d::UnitZ();
  for (std::size_t i = 0; i < est.size(); ++i) est[i].r_WC += (i % 2 ? d : -d) * dz;
  TrajectoryErrors e;
  std::string error;
  REQUIRE(evaluateTrajectory(gt, est, 0.001, 1.0, &e, &error));
  CHECK(e.ate_se3_rmse_m == doctest::Approx(d).epsilon(1e-3));
  CHECK(e.ate_se3_max_m == doctest::Approx(d).epsilon(1e-2));
}

TEST_CASE("association by time stamp: tolerance, gaps and each pose at most once") {
  const auto gt = helix(100, 0.1);
  std::vector<StampedPose> est;
  for (int i = 0; i < 100; ++i) {
    if (i % 10 == 3) continue;  // dropped frames
    StampedPose p = gt[i];
    p.t += (i % 2 ? 0.004 : -0.004);  // jitter inside a 5 ms tolerance
    est.push_back(p);
  }
  const auto pairs = associateByTime(gt, est, 0.005);
  CHECK(pairs.size() == 90);
  for (const auto& [g, j] : pairs) CHECK(std::fabs(gt[g].t - est[j].t) <= 0.005);
  CHECK(associateByTime(gt, est, 0.003).empty());
  // Two estimates near one ground-truth time: the nearer keeps it.
  std::vector<StampedPose> two = {gt[5], gt[5]};
  two[0].t -= 0.02;
  two[1].t += 0.01;
  const auto p2 = associateByTime(gt, two, 0.03);
  REQUIRE(p2.size() == 1);
  CHECK(p2[0].first == 5);
  CHECK(p2[0].second == 1);
}

TEST_CASE("Umeyama against a known similarity, and its degenerate inputs") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::Vector3d> src, dst;
  for (int i = 0; i < 30; ++i) {
    src.emplace_back(u(rng), u(rng), u(rng));
    dst.push_back(2.5 * (kR * src.back()) + kT);
  }
  Similarity T;
  REQUIRE(umeyamaAlignment(src, dst, true, &T));
  CHECK(T.s == doctest::Approx(2.5).epsilon(1e-12));
  CHECK((T.R - kR.toRotationMatrix()).norm() < 1e-12);
  CHECK((T.t - kT).norm() < 1e-12);
  // Fewer than 3 points, or all coincident: no unique alignment.
  CHECK_FALSE(umeyamaAlignment({src[0], src[1]}, {dst[0], dst[1]}, false, &T));
  std::vector<Eigen::Vector3d> same(5, src[0]);
  CHECK_FALSE(umeyamaAlignment(same, same, true, &T));
  TrajectoryErrors e;
  std::string error;
  CHECK_FALSE(evaluateTrajectory(helix(2, 0.1), helix(2, 0.1), 0.01, 1.0, &e, &error));
  CHECK(error.find("associate") != std::string::npos);
}
