// EuRoC ASL ground truth, state_groundtruth_estimate0/data.csv (dataset.hpp):
// `timestamp [ns], p_RS_R x, y, z [m], q_RS w, x, y, z, v..., b_w..., b_a...`
// — the pose of the body (IMU) frame S in the world R. Only the first 8
// columns are read; the line must have at least those.
#include <didslam/file/dataset.hpp>

#include "pose_line.hpp"
#include "text_fields.hpp"

namespace didslam::file {

Status parseEurocGroundTruth(std::string_view text, const std::string& name, std::vector<TimedPose>* out,
                             std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(name, "no output given");
    return Status::kInvalidArgument;
  }
  std::vector<TimedPose> poses;
  detail::LineReader lines(text);
  std::string_view line;
  int number = 0;
  std::int64_t previous_ns = 0;
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    std::string_view f[8];
    const int n = detail::splitFields(line, true, f, 8);
    if (n < 8) {
      *err = detail::lineError(name, number, std::to_string(n) +
                                                 " fields, expected at least 8: timestamp_ns, px, py, pz, qw, qx, qy, qz");
      return Status::kBadData;
    }
    std::int64_t t_ns = 0;
    if (!detail::parseInt64(f[0], &t_ns) || t_ns < 0) {
      *err = detail::lineError(name, number, "timestamp " + detail::quoted(f[0]) + " is not a count of nanoseconds");
      return Status::kBadData;
    }
    if (!poses.empty() && t_ns <= previous_ns) {
      *err = detail::lineError(name, number, "timestamp " + detail::quoted(f[0]) +
                                                 " is not after the previous one: time stamps out of order");
      return Status::kBadData;
    }
    double v[7];
    for (int i = 0; i < 7; ++i) {
      if (!detail::parseDouble(f[i + 1], &v[i])) {
        *err = detail::lineError(name, number, "field " + std::to_string(i + 2) + " " + detail::quoted(f[i + 1]) +
                                                   " is not a number");
        return Status::kBadData;
      }
    }
    TimedPose p;
    std::string reason;
    if (!detail::makeTimedPose(double(t_ns) * 1e-9, v, v + 3, &p, &reason)) {
      *err = detail::lineError(name, number, reason);
      return Status::kBadData;
    }
    previous_ns = t_ns;
    poses.push_back(p);
  }
  *out = std::move(poses);
  return Status::kOk;
}

}  // namespace didslam::file
