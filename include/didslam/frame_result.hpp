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
  kDegraded,  ///< a frame without accepted matches (or frozen), a skipped update, or a time gap
  kLost,      ///< no longer supported by matches: the pose is not a measurement (SPEC §8a)
  kReset,     ///< relocalisation disabled: after kLost, map cleared, mapping restarted at the last pose
  kRelocalised,  ///< the frame a lost engine found its pose in the relocalisation map again
};

/// "ok", "degraded", "lost", "reset", "relocalised".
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
  /// The median over the visible features of sqrt(trace(S_i) / 2), pixels:
  /// how far the prediction confines where features are (0: none visible).
  float search_sigma_px = 0.0f;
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
  /// Of min_predicted_for_support or more features predicted in view, fewer
  /// than min_support_fraction were accepted, or three or more pairs were
  /// rejected against fewer accepted: the update was not applied and the
  /// frame counts as one without an accepted match.
  bool unsupported = false;
  /// The image is the previous frame's (the same pixels at a sparse
  /// lattice): predicted through, nothing matched, nothing detected.
  bool frozen = false;
  /// The frame was searched a second time with its prediction widened
  /// (EngineParams::widen_match_fraction): the counts and the verdict are
  /// the second's, search_windows and the times both searches' (each search
  /// within search.budget_windows, so such a frame may use twice it).
  bool widened = false;
  /// A lost engine's relocalisation attempt this frame (SPEC §8a): pairs
  /// of map points and corners, and the inliers of the pose found (0 when
  /// none was).
  int reloc_pairs = 0;
  int reloc_inliers = 0;
  StageTimes times;
};

}  // namespace didslam
