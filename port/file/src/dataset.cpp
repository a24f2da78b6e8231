// openDataset: layout detection and the assembled index (dataset.hpp).
#include <didslam/file/dataset.hpp>

#include <didslam/file/calibration_file.hpp>
#include <didslam/file/tum_trajectory.hpp>

#include <dirent.h>
#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "read_file.hpp"
#include "text_fields.hpp"

namespace didslam::file {

const char* toString(DatasetLayout layout) {
  switch (layout) {
    case DatasetLayout::kTum: return "TUM";
    case DatasetLayout::kEuroc: return "EuRoC";
    case DatasetLayout::kPlain: return "plain";
  }
  return "unknown";
}

namespace {

bool hasImageExtension(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = name.substr(dot + 1);
  for (char& c : ext) c = (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c;
  return ext == "pgm" || ext == "png" || ext == "jpg" || ext == "jpeg";
}

// The image files directly in `dir`, naturally ordered.
Status listImages(const std::string& dir, std::vector<std::string>* names, std::string* error) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) {
    *error = detail::fileError(dir, std::string("cannot list the folder (") + std::strerror(errno) + ")");
    return Status::kBadData;
  }
  std::vector<std::string> found;
  while (const dirent* e = ::readdir(d)) {
    std::string name = e->d_name;
    if (name.empty() || name[0] == '.' || !hasImageExtension(name)) continue;
    if (!detail::isRegularFile(dir + "/" + name)) continue;
    found.push_back(std::move(name));
  }
  ::closedir(d);
  std::sort(found.begin(), found.end(),
            [](const std::string& a, const std::string& b) { return naturalLess(a, b); });
  *names = std::move(found);
  return Status::kOk;
}

Status readText(const std::string& path, std::string* text, std::string* error) {
  return detail::readTextFile(path, text, error);
}

void takeFrames(FrameList&& list, DatasetIndex* index) {
  index->frame_paths = std::move(list.paths);
  index->frame_times = std::move(list.times);
  index->frame_times_ns = std::move(list.times_ns);
  index->dropped_out_of_order = list.dropped_out_of_order;
  index->first_dropped = std::move(list.first_dropped);
}

// calibration.txt of a TUM or plain folder, when present.
Status optionalCalibration(const std::string& dir, DatasetIndex* index, std::string* error) {
  const std::string path = dir + "/calibration.txt";
  if (!detail::isRegularFile(path)) return Status::kOk;
  const Status s = readCalibrationFile(path, &index->calibration, error);
  if (s != Status::kOk) return s;
  index->has_calibration = true;
  index->calibration_source = path;
  return Status::kOk;
}

Status openEuroc(const std::string& mav, DatasetIndex* index, std::string* error) {
  const std::string cam = mav + "/cam0";
  const std::string csv = cam + "/data.csv";
  std::string text;
  Status s = readText(csv, &text, error);
  if (s != Status::kOk) return s;
  FrameList list;
  s = parseEurocFrameList(text, csv, cam + "/data", &list, error);
  if (s != Status::kOk) return s;
  takeFrames(std::move(list), index);

  Pose<double> T_BS;
  bool has_T_BS = false;
  const std::string yaml = cam + "/sensor.yaml";
  if (detail::isRegularFile(yaml)) {
    s = readText(yaml, &text, error);
    if (s == Status::kOk) s = parseEurocSensorYaml(text, yaml, &index->calibration, &T_BS, &has_T_BS, error);
    if (s != Status::kOk) return s;
    index->has_calibration = true;
    index->calibration_source = yaml;
  } else {
    index->notes.push_back(yaml + ": absent, no calibration from the dataset");
  }

  const std::string gt = mav + "/state_groundtruth_estimate0/data.csv";
  if (detail::isRegularFile(gt)) {
    s = readText(gt, &text, error);
    std::vector<TimedPose> body;
    if (s == Status::kOk) s = parseEurocGroundTruth(text, gt, &body, error);
    if (s != Status::kOk) return s;
    if (!has_T_BS) index->notes.push_back(gt + ": no T_BS in sensor.yaml, the body poses are taken as the camera's");
    // The ground truth is the body S in the world R; the camera is
    // T_WC = T_RS * T_BS: r_WC = r_RS + R_RS r_BS, q_WC = q_RS (x) q_BS.
    const Eigen::Quaterniond q_BS(T_BS.q_WC(0), T_BS.q_WC(1), T_BS.q_WC(2), T_BS.q_WC(3));
    const Eigen::Vector3d r_BS = T_BS.r_WC;
    for (TimedPose& p : body) {
      const Eigen::Quaterniond q_RS(p.T_WC.q_WC(0), p.T_WC.q_WC(1), p.T_WC.q_WC(2), p.T_WC.q_WC(3));
      const Eigen::Quaterniond q_WC = (q_RS * q_BS).normalized();
      p.T_WC.r_WC = p.T_WC.r_WC + q_RS.toRotationMatrix() * r_BS;
      p.T_WC.q_WC = Quat<double>(q_WC.w(), q_WC.x(), q_WC.y(), q_WC.z());
    }
    index->ground_truth = std::move(body);
    index->ground_truth_source = gt;
  }
  return Status::kOk;
}

Status openTum(const std::string& dir, DatasetIndex* index, std::string* error) {
  const std::string rgb = dir + "/rgb.txt";
  std::string text;
  Status s = readText(rgb, &text, error);
  if (s != Status::kOk) return s;
  FrameList list;
  s = parseTumFrameList(text, rgb, dir, &list, error);
  if (s != Status::kOk) return s;
  takeFrames(std::move(list), index);
  const std::string gt = dir + "/groundtruth.txt";
  if (detail::isRegularFile(gt)) {
    s = readTumTrajectory(gt, &index->ground_truth, error);
    if (s != Status::kOk) return s;
    index->ground_truth_source = gt;
  }
  return optionalCalibration(dir, index, error);
}

Status openPlain(const std::string& dir, double fps, DatasetIndex* index, std::string* error) {
  std::vector<std::string> names;
  Status s = listImages(dir, &names, error);
  if (s != Status::kOk) return s;
  if (names.empty()) {
    *error = detail::fileError(dir, "no frames: no rgb.txt (TUM), no mav0/cam0/data.csv (EuRoC) and no "
                                    ".pgm/.png/.jpg files (plain folder)");
    return Status::kNotFound;
  }
  std::vector<double> times;
  std::vector<std::int64_t> times_ns;
  const std::string times_path = dir + "/times.txt";
  if (detail::isRegularFile(times_path)) {
    std::string text;
    s = readText(times_path, &text, error);
    if (s == Status::kOk) s = parseTimesFile(text, times_path, names.size(), &times, &times_ns, error);
    if (s != Status::kOk) return s;
    if (times.size() < names.size()) {
      // A recording cut between a frame and its time: the frames past the
      // last time have none, and are left out.
      index->frames_without_time = int(names.size() - times.size());
      index->notes.push_back(times_path + ": " + std::to_string(times.size()) + " times for " +
                             std::to_string(names.size()) + " frames: the last " +
                             std::to_string(index->frames_without_time) + " left out (no time)");
      names.resize(times.size());
    }
  } else {
    if (!(fps > 0) || !std::isfinite(fps)) {
      *error = detail::fileError(dir, "plain folder without times.txt: a frame rate > 0 is needed (--fps)");
      return Status::kInvalidArgument;
    }
    index->times_from_fps = true;
    times.resize(names.size());
    times_ns.resize(names.size());
    for (std::size_t i = 0; i < names.size(); ++i) {
      times[i] = double(i) / fps;
      times_ns[i] = std::llround(double(i) * 1e9 / fps);
    }
  }
  FrameList list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!list.times_ns.empty() && times_ns[i] <= list.times_ns.back()) {
      if (list.dropped_out_of_order == 0)
        // The i-th time, not the i-th line: comments may sit between them.
        list.first_dropped = detail::fileError(times_path, "time " + std::to_string(i + 1) + " (of " + names[i] +
                                                               ") is not after the previous frame's: frame dropped");
      ++list.dropped_out_of_order;
      continue;
    }
    list.paths.push_back(dir + "/" + names[i]);
    list.times.push_back(times[i]);
    list.times_ns.push_back(times_ns[i]);
  }
  takeFrames(std::move(list), index);
  return optionalCalibration(dir, index, error);
}

}  // namespace

Status openDataset(const std::string& dir_in, double fps, DatasetIndex* out, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(dir_in, "no output given");
    return Status::kInvalidArgument;
  }
  std::string dir = dir_in;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  if (dir.empty()) {
    *err = "openDataset: no folder given";
    return Status::kInvalidArgument;
  }
  if (!detail::isDirectory(dir)) {
    const bool exists = ::access(dir.c_str(), F_OK) == 0;
    *err = detail::fileError(dir, exists ? "is not a folder" : "no such folder");
    return exists ? Status::kBadData : Status::kNotFound;
  }
  DatasetIndex index;
  index.root = dir_in;
  Status s = Status::kOk;
  if (detail::isRegularFile(dir + "/mav0/cam0/data.csv")) {
    index.layout = DatasetLayout::kEuroc;
    s = openEuroc(dir + "/mav0", &index, err);
  } else if (detail::isRegularFile(dir + "/cam0/data.csv")) {
    index.layout = DatasetLayout::kEuroc;
    s = openEuroc(dir, &index, err);
  } else if (detail::isRegularFile(dir + "/rgb.txt")) {
    index.layout = DatasetLayout::kTum;
    s = openTum(dir, &index, err);
  } else {
    index.layout = DatasetLayout::kPlain;
    s = openPlain(dir, fps, &index, err);
  }
  if (s != Status::kOk) return s;
  if (index.frame_paths.empty()) {
    *err = detail::fileError(dir, std::string("the ") + toString(index.layout) + " index lists no frames");
    return Status::kNotFound;
  }
  *out = std::move(index);
  return Status::kOk;
}

}  // namespace didslam::file
