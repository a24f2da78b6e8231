// One time-stamped pose from the numbers of a trajectory line (private):
// shared by the TUM and EuRoC ground-truth readers.
#pragma once

#include <didslam/file/tum_trajectory.hpp>

#include <cmath>
#include <string>

#include "text_fields.hpp"

namespace didslam::file::detail {

/// Builds *out from t (s), r = (x, y, z) and q = (w, x, y, z); q is
/// normalised. False, with *reason, for a non-finite value or a quaternion
/// whose norm is outside [0.5, 2] (zero or garbled, not just rounded).
inline bool makeTimedPose(double t, const double* r, const double* q_wxyz, TimedPose* out, std::string* reason) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(r[i])) {
      *reason = "a position is not finite";
      return false;
    }
  double n2 = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(q_wxyz[i])) {
      *reason = "a quaternion component is not finite";
      return false;
    }
    n2 += q_wxyz[i] * q_wxyz[i];
  }
  const double n = std::sqrt(n2);
  if (!(n >= 0.5 && n <= 2.0)) {
    *reason = "quaternion norm " + std::to_string(n) + " is not close to 1";
    return false;
  }
  out->t = t;
  out->T_WC.r_WC = Vec3<double>(r[0], r[1], r[2]);
  out->T_WC.q_WC = Quat<double>(q_wxyz[0] / n, q_wxyz[1] / n, q_wxyz[2] / n, q_wxyz[3] / n);
  return true;
}

}  // namespace didslam::file::detail
