// ATE and RPE (trajectory_metrics.hpp). Umeyama's closed form: with the
// centred point sets, the SVD of their cross-covariance gives the rotation
// (with the sign fix that keeps det R = +1), the variance of src the scale.
#include "trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace didslam::tool {

std::vector<std::pair<int, int>> associateByTime(const std::vector<StampedPose>& gt,
                                                 const std::vector<StampedPose>& est,
                                                 double tolerance_s) {
  if (gt.empty()) return {};
  std::vector<int> best_est(gt.size(), -1);  // gt index -> est index holding it
  std::vector<double> best_dt(gt.size(), 0.0);
  std::size_t k = 0;
  for (std::size_t j = 0; j < est.size(); ++j) {
    const double t = est[j].t;
    while (k + 1 < gt.size() && gt[k + 1].t <= t) ++k;
    // Nearest of gt[k] and gt[k + 1].
    std::size_t g = k;
    if (k + 1 < gt.size() && std::fabs(gt[k + 1].t - t) < std::fabs(gt[k].t - t)) g = k + 1;
    const double dt = std::fabs(gt[g].t - t);
    if (!(dt <= tolerance_s)) continue;
    if (best_est[g] < 0 || dt < best_dt[g]) {
      best_est[g] = int(j);
      best_dt[g] = dt;
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t g = 0; g < gt.size(); ++g)
    if (best_est[g] >= 0) pairs.emplace_back(int(g), best_est[g]);
  return pairs;
}

bool umeyamaAlignment(const std::vector<Eigen::Vector3d>& src,
                      const std::vector<Eigen::Vector3d>& dst, bool with_scale, Similarity* out) {
  const std::size_t n = src.size();
  if (n < 3 || dst.size() != n) return false;
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mu_s += src[i];
    mu_d += dst[i];
  }
  mu_s /= double(n);
  mu_d /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    cov += (dst[i] - mu_d) * (src[i] - mu_s).transpose();
    var_s += (src[i] - mu_s).squaredNorm();
  }
  cov /= double(n);
  var_s /= double(n);
  if (!(var_s > 0)) return false;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) D(2, 2) = -1;
  out->R = svd.matrixU() * D * svd.matrixV().transpose();
  out->s = with_scale ? (svd.singularValues().asDiagonal() * D).trace() / var_s : 1.0;
  out->t = mu_d - out->s * out->R * mu_s;
  return std::isfinite(out->s) && out->s > 0;
}

namespace {

double rmse(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
            const Similarity& T, double* max_err) {
  double sum = 0, mx = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = (T.s * T.R * a[i] + T.t - b[i]).norm();
    sum += e * e;
    mx = std::max(mx, e);
  }
  if (max_err) *max_err = mx;
  return std::sqrt(sum / double(a.size()));
}

Eigen::Isometry3d toIsometry(const StampedPose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.q_WC.normalized().toRotationMatrix();
  T.translation() = p.r_WC;
  return T;
}

}  // namespace

bool evaluateTrajectory(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                        double tolerance_s, double rpe_delta_s, TrajectoryErrors* out,
                        std::string* error) {
  const std::vector<std::pair<int, int>> pairs = associateByTime(gt, est, tolerance_s);
  TrajectoryErrors e;
  e.associated = int(pairs.size());
  e.rpe_delta_s = rpe_delta_s;
  if (pairs.size() < 3) {
    *error = "only " + std::to_string(pairs.size()) +
             " poses associate by time stamp (need 3; check the tolerance and the time bases)";
    return false;
  }
  std::vector<Eigen::Vector3d> p_est, p_gt;
  for (const auto& [g, j] : pairs) {
    p_gt.push_back(gt[g].r_WC);
    p_est.push_back(est[j].r_WC);
  }
  for (std::size_t i = 1; i < p_gt.size(); ++i) e.path_length_m += (p_gt[i] - p_gt[i - 1]).norm();
  e.ate_raw_rmse_m = rmse(p_est, p_gt, Similarity{}, nullptr);
  Similarity se3, sim3;
  if (!umeyamaAlignment(p_est, p_gt, false, &se3) || !umeyamaAlignment(p_est, p_gt, true, &sim3)) {
    *error = "the associated positions are degenerate (all coincident): no alignment";
    return false;
  }
  e.ate_se3_rmse_m = rmse(p_est, p_gt, se3, &e.ate_se3_max_m);
  e.ate_sim3_rmse_m = rmse(p_est, p_gt, sim3, nullptr);
  e.sim3_scale = sim3.s;

  // RPE (Sturm et al. 2012): for each associated pose i, the first pose j at
  // least delta later; E = (G_i^-1 G_j)^-1 (E_i^-1 E_j). No alignment needed.
  double sum_t = 0, sum_r = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const double ti = est[pairs[i].second].t;
    if (j < i) j = i;
    while (j < pairs.size() && est[pairs[j].second].t < ti + rpe_delta_s - 1e-9) ++j;
    if (j >= pairs.size()) break;
    const Eigen::Isometry3d dG = toIsometry(gt[pairs[i].first]).inverse() * toIsometry(gt[pairs[j].first]);
    const Eigen::Isometry3d dE =
        toIsometry(est[pairs[i].second]).inverse() * toIsometry(est[pairs[j].second]);
    const Eigen::Isometry3d E = dG.inverse() * dE;
    sum_t += E.translation().squaredNorm();
    const double c = std::clamp((E.linear().trace() - 1.0) / 2.0, -1.0, 1.0);
    const double angle = std::acos(c);
    sum_r += angle * angle;
    ++e.rpe_pairs;
  }
  if (e.rpe_pairs > 0) {
    e.rpe_trans_rmse_m = std::sqrt(sum_t / e.rpe_pairs);
    e.rpe_rot_rmse_deg = std::sqrt(sum_r / e.rpe_pairs) * 180.0 / 3.14159265358979323846;
  }
  *out = e;
  return true;
}

}  // namespace didslam::tool
