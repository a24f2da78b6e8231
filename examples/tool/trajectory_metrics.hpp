// Trajectory evaluation (SPEC §13): association of two trajectories by time
// stamp, Umeyama alignment in SE(3) and Sim(3), ATE and RPE. Tool-side
// (double precision, std containers), over camera-to-world poses T_WC.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace didslam::tool {

/// One pose of a trajectory: T_WC at time t (seconds).
struct StampedPose {
  double t = 0;
  Eigen::Vector3d r_WC = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WC = Eigen::Quaterniond::Identity();
};

/// A didslam pose (q_WC stored w x y z, StateLayout) as a StampedPose.
/// Eigen's Quaterniond built from a 4-vector would read it x y z w: never
/// assign the two directly.
template <typename Scalar>
StampedPose stampedPose(double t, const Eigen::Matrix<Scalar, 3, 1>& r_WC,
                        const Eigen::Matrix<Scalar, 4, 1>& q_WC_wxyz) {
  StampedPose p;
  p.t = t;
  p.r_WC = r_WC.template cast<double>();
  p.q_WC = Eigen::Quaterniond(double(q_WC_wxyz(0)), double(q_WC_wxyz(1)), double(q_WC_wxyz(2)),
                              double(q_WC_wxyz(3)));
  return p;
}

/// Pairs (index into gt, index into est) whose time stamps differ by at most
/// tolerance_s. Both inputs must be sorted by time. Each pose is used at most
/// once: an estimate takes the nearest ground-truth time, and of two
/// estimates wanting the same ground truth the nearer keeps it.
std::vector<std::pair<int, int>> associateByTime(const std::vector<StampedPose>& gt,
                                                 const std::vector<StampedPose>& est,
                                                 double tolerance_s);

/// The similarity dst ≈ s R src + t (s = 1 for SE(3)).
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1;
};

/// Umeyama (1991): the least-squares R, t (and s if with_scale) taking
/// src[i] to dst[i]. False when fewer than 3 points or the points are all
/// coincident (no unique rotation).
bool umeyamaAlignment(const std::vector<Eigen::Vector3d>& src,
                      const std::vector<Eigen::Vector3d>& dst, bool with_scale, Similarity* out);

/// What `didslam eval` and `didslam run` report.
struct TrajectoryErrors {
  int associated = 0;          ///< pose pairs matched by time stamp
  double path_length_m = 0;    ///< of the ground truth over the associated poses
  // Absolute trajectory error, positions.
  double ate_raw_rmse_m = 0;   ///< without any alignment (the metric start alone)
  double ate_se3_rmse_m = 0;   ///< after the best rigid alignment
  double ate_se3_max_m = 0;
  double ate_sim3_rmse_m = 0;  ///< after the best similarity
  double sim3_scale = 1;       ///< s of that similarity (1 = no scale error)
  // Relative pose error over delta_s (poses delta_s apart in the estimate).
  double rpe_delta_s = 1;
  int rpe_pairs = 0;
  double rpe_trans_rmse_m = 0;
  double rpe_rot_rmse_deg = 0;
};

/// Associates, aligns and measures; false with *error when fewer than 3
/// poses associate or the alignment is degenerate.
bool evaluateTrajectory(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                        double tolerance_s, double rpe_delta_s, TrajectoryErrors* out,
                        std::string* error);

}  // namespace didslam::tool
