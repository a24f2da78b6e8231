// FrameResult: the per-frame output of the virtual sensor (SPEC §10) — the
// pose and its covariance, the tracking state, and what each stage did.
#pragma once

#include <cstdint>

#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// How well the engine is tracking (SPEC §10).
enum class TrackingState : std::uint8_t {
  kOk,        ///< matches accepted, the estimate is being corrected
  kDegraded,  ///< a frame without accepted matches, a skipped update, or a time gap
  kLost,      ///< lost_frames frames in a row without an accepted match
  kReset,     ///< after kLost: map cleared, velocities zeroed, mapping restarted at the last pose
};

/// "ok", "degraded", "lost", "reset".
const char* toString(TrackingState state);

/// A stage's wall time in microseconds from two clock readings in ns.
inline float stageMicroseconds(std::int64_t from_ns, std::int64_t to_ns) {
  return float(to_ns - from_ns) * 1e-3f;
}

/// Per-stage wall time of a frame, microseconds (0 without a clock). Float:
/// a frame's stages take well under a second (float keeps 0.1 µs there),
/// and on a single-precision FPU double would be software every frame.
struct StageTimes {
  float prediction_us = 0;
  float measurement_us = 0;   ///< measurement prediction and S_i
  float search_us = 0;        ///< active search
  float validation_us = 0;    ///< joint innovation and batch validation
  float update_us = 0;
  float detection_us = 0;     ///< candidate tracking and corner detection
  float promotion_us = 0;     ///< DI-D parallax tests and promotion
  float total_us = 0;
};

/// The per-frame output of the virtual sensor (SPEC §10).
template <typename S>
struct FrameResult {
  /// kOk when the frame was processed. kInvalidArgument (null view),
  /// kBadData (wrong size, repeated or backwards time stamp), kBadState (not
  /// initialised): the frame was refused and the engine is unchanged.
  Status status = Status::kOk;
  TrackingState state = TrackingState::kOk;
  std::int64_t timestamp_ns = 0;
  std::uint32_t frame_index = 0;  ///< frames processed since init, the init frame being 0
  Pose<S> pose;                   ///< T_WC after the update
  Mat<S, 7, 7> pose_covariance = Mat<S, 7, 7>::Zero();  ///< of [r_WC, q_WC]
  Vec3<S> v_W = Vec3<S>::Zero();
  Vec3<S> w_C = Vec3<S>::Zero();
  int predicted = 0;    ///< features predicted inside the image
  int searched = 0;     ///< of those, searched (whole ellipse, or coarse-to-fine)
  std::int64_t search_windows = 0;  ///< ZNCC windows active search evaluated (the budget's unit)
  int matched = 0;      ///< m: pairs handed to the validator
  int rejected = 0;     ///< r: pairs the validator rejected
  int features = 0;     ///< features in the state after the frame
  int candidates = 0;   ///< DI-D candidates after the frame
  int initialised = 0;  ///< candidates promoted this frame
  int removed = 0;      ///< features removed this frame (aged out or rejected)
  int detected = 0;     ///< new candidates this frame
  std::int64_t validator_evaluated = 0;  ///< hypotheses (HOHCT) or nodes (JCBB)
  bool validator_budget_hit = false;
  Status filter_status = Status::kOk;  ///< of the update when it was skipped
  bool time_gap = false;               ///< dt exceeded max_gap_s
  StageTimes times;
};

}  // namespace didslam
