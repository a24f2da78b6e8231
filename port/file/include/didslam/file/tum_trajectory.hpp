// TUM trajectory files (SPEC §10): `t tx ty tz qx qy qz qw` a line —
// t in seconds, the camera centre r_WC in metres, the unit quaternion q_WC
// (Hamilton) with its scalar last, camera-to-world. '#' starts a comment that
// runs to the end of the line; blank lines are ignored.
//
// Time stamps must increase strictly: a line whose t is not after the
// previous one is an error naming its line (evaluation associates poses by
// time, and a file out of order is a broken file, not one to reorder
// silently). Quaternions are normalised on reading; one whose norm is not
// within [0.5, 2] (a zero or garbled one) is an error.
#pragma once

#include <didslam/pose.hpp>
#include <didslam/status.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace didslam::file {

/// A time-stamped pose: t in seconds, T_WC camera-to-world.
struct TimedPose {
  double t = 0.0;
  Pose<double> T_WC;
};

/// Reads `path`. kNotFound: no such file; kBadData: unreadable or a bad line
/// (error "path:line: reason"). An empty trajectory (no pose lines) is valid.
/// On error *out is unchanged.
Status readTumTrajectory(const std::string& path, std::vector<TimedPose>* out, std::string* error);

/// The same for text in memory; `name` starts the error messages.
/// kInvalidArgument for a null `out`.
Status parseTumTrajectory(std::string_view text, const std::string& name, std::vector<TimedPose>* out,
                          std::string* error);

}  // namespace didslam::file
