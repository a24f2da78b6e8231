// TUM trajectory files (tum_trajectory.hpp).
#include <didslam/file/tum_trajectory.hpp>

#include "pose_line.hpp"
#include "read_file.hpp"
#include "text_fields.hpp"

namespace didslam::file {

Status parseTumTrajectory(std::string_view text, const std::string& name, std::vector<TimedPose>* out,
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
  while (lines.next(&line, &number)) {
    if (line.empty()) continue;
    std::string_view f[8];
    const int n = detail::splitFields(line, false, f, 8);
    if (n != 8) {
      *err = detail::lineError(name, number, std::to_string(n) + " fields, expected 8: t tx ty tz qx qy qz qw");
      return Status::kBadData;
    }
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!detail::parseDouble(f[i], &v[i])) {
        *err = detail::lineError(name, number, "field " + std::to_string(i + 1) + " " + detail::quoted(f[i]) +
                                                   " is not a number");
        return Status::kBadData;
      }
    }
    if (!std::isfinite(v[0])) {
      *err = detail::lineError(name, number, "time " + detail::quoted(f[0]) + " is not finite");
      return Status::kBadData;
    }
    if (!poses.empty() && !(v[0] > poses.back().t)) {
      *err = detail::lineError(name, number, "time " + detail::quoted(f[0]) +
                                                 " is not after the previous pose's: time stamps out of order");
      return Status::kBadData;
    }
    const double q_wxyz[4] = {v[7], v[4], v[5], v[6]};  // TUM puts qw last
    TimedPose p;
    std::string reason;
    if (!detail::makeTimedPose(v[0], v + 1, q_wxyz, &p, &reason)) {
      *err = detail::lineError(name, number, reason);
      return Status::kBadData;
    }
    poses.push_back(p);
  }
  *out = std::move(poses);
  return Status::kOk;
}

Status readTumTrajectory(const std::string& path, std::vector<TimedPose>* out, std::string* error) {
  return detail::readThenParse(path, out, error, parseTumTrajectory);
}

}  // namespace didslam::file
