// run.png of `didslam run` and `didslam plot`: one figure of a run — the
// trajectory against the ground truth seen from above (metres, one scale on
// both axes), the position error over time, and the matched and rejected
// pairs per frame (the paper's Table 1 frame by frame).
#pragma once

#include <string>
#include <vector>

#include "trajectory_metrics.hpp"

namespace didslam::tool {

struct RunPlotData {
  std::string title;
  std::vector<StampedPose> estimate;      ///< trajectory.tum
  std::vector<StampedPose> ground_truth;  ///< may be empty
  struct FrameCounts {
    double t = 0;        ///< seconds
    int matched = 0;     ///< m, pairs handed to the validator
    int rejected = 0;    ///< r, pairs it rejected
    bool ok = true;      ///< tracking state "ok" (or the init frame)
  };
  std::vector<FrameCounts> frames;  ///< frames.csv, processed frames only
};

constexpr int kRunPlotWidth = 1200;
constexpr int kRunPlotHeight = 800;

/// Reads trajectory.tum and frames.csv of a run's output folder, and the
/// ground truth from gt_path (a TUM file; empty: DIR/groundtruth.tum if there).
/// False with *error naming the file and line that could not be read.
bool readRunPlotData(const std::string& run_dir, const std::string& gt_path, RunPlotData* out,
                     std::string* error);

/// Writes the kRunPlotWidth x kRunPlotHeight PNG; false with *error.
bool writeRunPlot(const std::string& path, const RunPlotData& data, std::string* error);

/// readRunPlotData + writeRunPlot into run_dir/run.png (what `didslam run`
/// calls at the end), with the ground truth the run had (may be empty).
bool plotRunFolder(const std::string& run_dir, const std::vector<StampedPose>& ground_truth,
                   std::string* error);

}  // namespace didslam::tool
