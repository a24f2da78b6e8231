// SPEC §10: the names of the tracking states, as frames.csv writes them.
#include <didslam/frame_result.hpp>

namespace didslam {

const char* toString(TrackingState state) {
  switch (state) {
    case TrackingState::kOk: return "ok";
    case TrackingState::kDegraded: return "degraded";
    case TrackingState::kLost: return "lost";
    case TrackingState::kReset: return "reset";
    case TrackingState::kRelocalised: return "relocalised";
  }
  return "unknown";
}

}  // namespace didslam
