// Where `didslam run` takes its frames from: the built-in synthetic
// sequence, a recorded dataset (port_file) or a live camera (port_v4l2).
// Each opener starts its port and gathers what the metric start needs — the
// calibration and the reference points of the first frame — and the ground
// truth where the source has one.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <didslam/camera_model.hpp>
#include <didslam/camera_port.hpp>
#include <didslam/pose.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include "trajectory_metrics.hpp"

namespace didslam::tool {

struct RunSource {
  CameraPort* port = nullptr;               ///< started, ready to acquire
  CameraIntrinsics<double> calibration{};
  std::vector<ReferencePoint<double>> references;  ///< pixels in the first frame
  std::vector<StampedPose> ground_truth;    ///< empty when the source has none
  std::string description;                  ///< one line for the report
  int total_frames = -1;                    ///< -1: unknown (a live camera)
  bool live = false;                        ///< a camera: frames may time out, it may vanish
  std::function<std::string()> last_error;  ///< the port's last message
  /// For a live camera: close, open, configure and start again (after
  /// kDeviceLost); kOk when the camera is back.
  std::function<Status()> reopen;
  std::shared_ptr<void> keep_alive;         ///< owns the port object
};

/// The synthetic camera of port_sim with its exact ground truth.
bool openSyntheticSource(const sim::SyntheticCameraConfig& config, RunSource* out,
                         std::string* error);

/// Whether this build has the file and V4L2 ports.
bool haveDatasetSource();
bool haveCameraSource();

/// A dataset folder (TUM, EuRoC or plain; port_file). The calibration comes
/// from calib_path when given, else from the dataset; the reference points
/// from refs_path, else from <dir>/reference_points.txt, unless
/// need_references is false (a marker start), when none are read. fps gives
/// the times of a plain folder without time stamps.
bool openDatasetSource(const std::string& dir, const std::string& calib_path,
                       const std::string& refs_path, double fps, bool need_references,
                       RunSource* out, std::string* error);

/// A V4L2 camera (port_v4l2); calib_path is required, and refs_path unless
/// need_references is false.
bool openCameraSource(const std::string& device, const std::string& calib_path,
                      const std::string& refs_path, const CameraRequest& request,
                      bool need_references, RunSource* out, std::string* error);

}  // namespace didslam::tool
