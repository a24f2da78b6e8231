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
};

/// A static string naming the status; never null.
const char* toString(Status s);

inline bool ok(Status s) { return s == Status::kOk; }

}  // namespace didslam
