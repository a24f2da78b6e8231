// The frame sources of `didslam run` (run_sources.hpp).
#include "run_sources.hpp"

#include <fstream>
#include <vector>

#if DIDSLAM_TOOL_HAS_FILE
#include <didslam/file/calibration_file.hpp>
#include <didslam/file/dataset.hpp>
#include <didslam/file/file_sequence.hpp>
#include <didslam/file/reference_points_file.hpp>
#endif
#if DIDSLAM_TOOL_HAS_V4L2
#include <didslam/v4l2/v4l2_camera.hpp>
#endif

namespace didslam::tool {

namespace {

// open -> configure -> start, each failure named.
bool startPort(CameraPort& port, const CameraRequest& request, const char* what,
               const std::function<std::string()>& last_error, std::string* error) {
  CameraFormat granted;
  Status st = port.open();
  const char* step = "open";
  if (st == Status::kOk) {
    step = "configure";
    st = port.configure(request, &granted);
  }
  if (st == Status::kOk) {
    step = "start";
    st = port.start();
  }
  if (st == Status::kOk) return true;
  std::string detail = last_error ? last_error() : std::string();
  *error = std::string(what) + ": " + step + " failed: " + toString(st) +
           (detail.empty() ? "" : " (" + detail + ")");
  return false;
}

StampedPose stamped(double t, const Pose<double>& T_WC) {
  return stampedPose<double>(t, T_WC.r_WC, T_WC.q_WC);
}

[[maybe_unused]] bool fileExists(const std::string& path) {
  return std::ifstream(path).good();
}

}  // namespace

bool openSyntheticSource(const sim::SyntheticCameraConfig& config, RunSource* out,
                         std::string* error) {
  struct Owned {
    std::vector<std::uint8_t> buffer;
    std::unique_ptr<sim::SyntheticCamera> camera;
  };
  auto owned = std::make_shared<Owned>();
  owned->buffer.resize(std::size_t(config.width > 0 ? config.width : 1) *
                       std::size_t(config.height > 0 ? config.height : 1));
  owned->camera = std::make_unique<sim::SyntheticCamera>(config, owned->buffer.data(),
                                                         owned->buffer.size());
  sim::SyntheticCamera& cam = *owned->camera;
  CameraRequest req;
  req.width = config.width;
  req.height = config.height;
  req.fps = config.fps;
  if (!startPort(cam, req, "synthetic camera", nullptr, error)) return false;
  out->port = &cam;
  out->calibration = cam.intrinsics();
  ReferencePoint<double> refs[8];
  const int n = cam.referencePoints(refs, 8);
  out->references.assign(refs, refs + n);
  for (int i = 0; i < cam.frameCount(); ++i) {
    Pose<double> T;
    if (cam.groundTruth(i, &T) == Status::kOk)
      out->ground_truth.push_back(stamped(double(cam.frameTime(i)) * 1e-9, T));
  }
  out->total_frames = cam.frameCount();
  out->last_error = [] { return std::string(); };
  out->keep_alive = owned;
  return true;
}

#if DIDSLAM_TOOL_HAS_FILE
bool haveDatasetSource() { return true; }
#else
bool haveDatasetSource() { return false; }
#endif
#if DIDSLAM_TOOL_HAS_V4L2
bool haveCameraSource() { return true; }
#else
bool haveCameraSource() { return false; }
#endif

#if DIDSLAM_TOOL_HAS_FILE
namespace {

bool readCalibrationAndReferences(const std::string& calib_path, const std::string& refs_path,
                                  bool need_references, RunSource* out, std::string* error) {
  if (!calib_path.empty() &&
      file::readCalibrationFile(calib_path, &out->calibration, error) != Status::kOk)
    return false;
  if (!need_references) return true;  // a marker start: its corners are the points
  if (refs_path.empty()) {
    *error = "no reference points: pass --refs FILE (SPEC §9: one 'X Y Z u v' a line)";
    return false;
  }
  return file::readReferencePoints(refs_path, &out->references, error) == Status::kOk;
}

}  // namespace
#endif

bool openDatasetSource(const std::string& dir, const std::string& calib_path,
                       const std::string& refs_path, double fps, bool need_references,
                       RunSource* out, std::string* error) {
#if DIDSLAM_TOOL_HAS_FILE
  auto index = std::make_shared<file::DatasetIndex>();
  if (file::openDataset(dir, fps, index.get(), error) != Status::kOk) return false;
  if (calib_path.empty()) {
    if (!index->has_calibration) {
      *error = dir + ": the dataset has no calibration: pass --calib FILE";
      return false;
    }
    out->calibration = index->calibration;
  }
  std::string refs = refs_path;
  if (refs.empty() && fileExists(dir + "/reference_points.txt")) refs = dir + "/reference_points.txt";
  if (!readCalibrationAndReferences(calib_path, refs, need_references, out, error)) return false;
  for (const file::TimedPose& p : index->ground_truth)
    out->ground_truth.push_back(stamped(p.t, p.T_WC));
  struct Owned {
    std::shared_ptr<file::DatasetIndex> index;
    std::unique_ptr<file::FileSequence> sequence;
  };
  auto owned = std::make_shared<Owned>();
  owned->index = index;
  owned->sequence = std::make_unique<file::FileSequence>(*index);
  file::FileSequence* seq = owned->sequence.get();
  out->last_error = [seq] { return seq->lastError(); };
  CameraRequest req;  // the dataset's own size
  if (!startPort(*seq, req, dir.c_str(), out->last_error, error)) return false;
  out->port = seq;
  out->total_frames = int(index->frame_paths.size());
  out->description = dir + " (" + file::toString(index->layout) + ", " +
                     std::to_string(index->frame_paths.size()) + " frames" +
                     (index->ground_truth.empty() ? "" : ", with ground truth") + ")";
  out->keep_alive = owned;
  return true;
#else
  (void)dir, (void)calib_path, (void)refs_path, (void)fps, (void)need_references, (void)out;
  *error = "this build has no file port (libpng/libjpeg were not found): --dataset is unavailable";
  return false;
#endif
}

bool openCameraSource(const std::string& device, const std::string& calib_path,
                      const std::string& refs_path, const CameraRequest& request,
                      bool need_references, RunSource* out, std::string* error) {
#if DIDSLAM_TOOL_HAS_V4L2 && DIDSLAM_TOOL_HAS_FILE
  if (calib_path.empty()) {
    *error = "--camera needs --calib FILE (width height fx fy cx cy k1 k2 p1 p2 k3)";
    return false;
  }
  if (!readCalibrationAndReferences(calib_path, refs_path, need_references, out, error)) return false;
  v4l2::V4l2Options options;
  options.device = device;
  auto camera = std::make_shared<v4l2::V4l2Camera>(options);
  v4l2::V4l2Camera* cam = camera.get();
  out->last_error = [cam] { return cam->lastError(); };
  if (!startPort(*cam, request, device.c_str(), out->last_error, error)) return false;
  out->reopen = [cam, request] {
    cam->close();
    CameraFormat granted;
    Status st = cam->open();
    if (st == Status::kOk) st = cam->configure(request, &granted);
    if (st == Status::kOk) st = cam->start();
    return st;
  };
  out->port = cam;
  out->live = true;
  out->description = device + " (live V4L2 camera)";
  out->keep_alive = camera;
  return true;
#else
  (void)device, (void)calib_path, (void)refs_path, (void)request, (void)need_references, (void)out;
  *error = "this build has no V4L2 port (libv4l2 was not found): --camera is unavailable";
  return false;
#endif
}

}  // namespace didslam::tool
