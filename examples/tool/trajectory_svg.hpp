// trajectory.svg of `didslam run`: a top view and a side view of the
// estimated trajectory and map points, with the ground truth beside it when
// there is one (like the paper's Fig. 8).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace didslam::tool {

struct TrajectoryPlot {
  std::string title;
  std::vector<Eigen::Vector3d> estimate;      ///< r_WC per frame, metres
  std::vector<Eigen::Vector3d> ground_truth;  ///< may be empty
  std::vector<Eigen::Vector3d> map_points;    ///< last estimate of each feature
};

/// Writes the SVG. The world frame of a dataset has no agreed "up", so the
/// views are the trajectory's own: the top view looks along its direction of
/// least extent, the side view along its middle one (principal axes of the
/// ground truth, or of the estimate without one). Map points far outside the
/// trajectory's extent are left out and counted in the caption. False with
/// *error when the file cannot be written.
bool writeTrajectorySvg(const std::string& path, const TrajectoryPlot& plot, std::string* error);

}  // namespace didslam::tool
