// Status: what a fallible didslam call reports (STYLE 9).
#pragma once

#include <cstdint>

namespace didslam {

/// Every fallible call returns one of these. A call that does not return
/// kOk leaves the object it was called on unchanged, unless its
/// documentation says otherwise.
enum class [[nodiscard]] Status : std::uint8_t {
  kOk = 0,
  kInvalidArgument,     ///< an argument is out of its documented range
  kNonFinite,           ///< a NaN or Inf in an input, or produced by the computation
  kNotPositiveDefinite, ///< a covariance that must be SPD is not (Cholesky failed)
  kCapacityExceeded,    ///< a compile-time capacity would be exceeded (map full, …)
  kNotFound,            ///< an index or id that does not exist
  kBehindCamera,        ///< a point with h_z <= 0 cannot be projected
  kOutsideImage,        ///< a projection falls outside the usable image
  kNotConverged,        ///< a bounded iteration ended before its tolerance
  kDegenerate,          ///< the geometry does not determine the answer
  kBudgetExhausted,     ///< a work budget was used up; the result is flagged
  // Camera ports and frames (SPEC §12).
  kEndOfStream,         ///< a recorded or simulated sequence has no more frames
  kTimeout,             ///< no frame arrived within the requested time
  kDeviceLost,          ///< the camera vanished (unplugged, ENODEV, EIO)
  kUnsupportedFormat,   ///< the camera or file offers no usable format or size
  kBadData,             ///< a frame or file is corrupt, truncated or of the wrong size
  kBadState,            ///< the call is not valid in the object's current state
};

/// A static string naming the status; never null.
const char* toString(Status s);

inline bool ok(Status s) { return s == Status::kOk; }

}  // namespace didslam
