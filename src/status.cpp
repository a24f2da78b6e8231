// Names of the status codes, as static strings (no heap formatting).
#include <didslam/status.hpp>

namespace didslam {

const char* toString(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kNonFinite: return "non-finite value";
    case Status::kNotPositiveDefinite: return "matrix not positive definite";
    case Status::kCapacityExceeded: return "capacity exceeded";
    case Status::kNotFound: return "not found";
    case Status::kBehindCamera: return "point behind the camera";
    case Status::kOutsideImage: return "outside the image";
    case Status::kNotConverged: return "iteration did not converge";
    case Status::kDegenerate: return "degenerate geometry";
    case Status::kBudgetExhausted: return "work budget exhausted";
    case Status::kEndOfStream: return "end of stream";
    case Status::kTimeout: return "timed out";
    case Status::kDeviceLost: return "device lost";
    case Status::kUnsupportedFormat: return "unsupported format";
    case Status::kBadData: return "bad data";
    case Status::kBadState: return "call not valid in this state";
  }
  return "unknown status";
}

}  // namespace didslam
