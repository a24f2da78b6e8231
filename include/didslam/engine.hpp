// Engine: Algorithm 1 of the paper end to end — grey frames in, poses out
// (SPEC §4, §7–§10). The virtual sensor.
#pragma once

#include <cstdint>

#include <didslam/active_search.hpp>
#include <didslam/camera_model.hpp>
#include <didslam/candidate_tracker.hpp>
#include <didslam/config.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/filter.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/pnp.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>
#include <didslam/validation.hpp>

namespace didslam {

/// The runtime parameters of the engine (SPEC §2, §4, §5, §7–§9). Plain
/// values, checked by Engine::init(). Units are SI unless suffixed.
template <typename S>
struct EngineParams {
  // Motion model (SPEC §2). The paper: sigma² = 4 at 15 fps on a smooth
  // hand-held path; real hand-held and drone footage turns harder (README,
  // "Real video": chosen over the three real sequences).
  S sigma_a = S(2);         ///< m/s²
  S sigma_alpha = S(4.5);   ///< rad/s²
  S sigma_px = S(1);      ///< R_uv = diag(sigma_px²), pixels
  // Initial state (SPEC §9): P0 around the PnP pose.
  S sigma_r0 = S(0.01);   ///< m
  S sigma_q0 = S(0.01);   ///< rad per axis
  S sigma_v0 = S(0.05);   ///< m/s (the camera starts at rest)
  S sigma_w0 = S(0.05);   ///< rad/s
  /// Reference points' world positions are known to this, metres; it sets
  /// their features' ray and inverse-depth variance.
  S sigma_reference_m = S(0.002);
  // Active search (SPEC §4).
  S chi2_search = S(5.991);  ///< gate of Eq. 9 (95 % of chi2(2))
  S n_sigma = S(3);          ///< bounding box of the search
  /// Larger ellipses are not searched, except in recovery (after frames
  /// without an accepted match), when their central part of this area is.
  S max_search_area_px = S(900);
  float tau_ncc = 0.8f;      ///< least ZNCC of a match
  // Validation (SPEC §5).
  ValidationMethod validator = ValidationMethod::kHohct;
  ValidationOptions validation{};
  // DI-D (SPEC §7).
  S alpha_min = S(0.0873);   ///< rad (paper: 5°)
  /// m: the least baseline of a parallax promotion, a floor against pose
  /// noise (the paper's 0.15 m suits one room; the parallax is the test).
  S b_min = S(0.01);
  /// A candidate tracked this long while the map is short of visible
  /// features is promoted whatever its parallax, its inverse depth fused
  /// with the prior below (SPEC §7; Civera's undelayed start): under
  /// rotation a candidate may never reach alpha_min.
  S candidate_wait_s = S(0.3);
  /// The inverse-depth prior: the median inverse depth of the map's visible
  /// features (1/depth_prior_m when none), with a standard deviation of
  /// rho_prior_ratio times itself.
  S depth_prior_m = S(2);
  S rho_prior_ratio = S(1);
  /// Candidate tracking (SPEC §7): a candidate is searched over the image
  /// band of its ray from candidate_min_depth_m to infinity, seen from the
  /// current pose, widened by this margin plus three sigma of the rotation
  /// the filter is unsure of between two frames.
  int track_half_window_px = 4;
  S candidate_min_depth_m = S(0.25);  ///< nearest depth a candidate may have
  float tau_track = 0.85f;         ///< least ZNCC to keep tracking a candidate
  int candidate_max_age = 90;      ///< frames a candidate may wait for parallax
  /// Candidates promoted in one frame at most; 0 = no limit (the paper).
  /// Beyond the paper: candidates detected together reach the parallax (or
  /// their wait) together, and a burst of promotions enters the map with
  /// errors correlated through one pose; the rest wait a frame, still tracked.
  int max_promotions_per_frame = 3;
  int min_features_on_screen = 20; ///< detect when visible features + candidates fall below
  CornerDetectorParams detector{};
  // Bounded map (SPEC §8).
  int age_max = 30;                ///< frames since the last validated match
  int reject_max = 3;              ///< consecutive validator rejections
  // Robustness.
  S max_gap_s = S(1);        ///< larger time gaps reset the velocities
  int lost_frames = 15;      ///< frames without an accepted match before a reset
  /// Optional monotonic clock for the per-stage times; null gives zeros (the
  /// core reads no clock of its own).
  std::int64_t (*clock_ns)() = nullptr;
};

/// How well the engine is tracking (SPEC §10).
enum class TrackingState : std::uint8_t {
  kOk,        ///< matches accepted, the estimate is being corrected
  kDegraded,  ///< a frame without accepted matches, a skipped update, or a time gap
  kLost,      ///< lost_frames frames in a row without an accepted match
  kReset,     ///< after kLost: map cleared, velocities zeroed, mapping restarted at the last pose
};

/// "ok", "degraded", "lost", "reset".
const char* toString(TrackingState state);

/// Per-stage wall time of a frame, microseconds (0 without a clock).
struct StageTimes {
  double prediction_us = 0;
  double measurement_us = 0;   ///< measurement prediction and S_i
  double search_us = 0;        ///< active search
  double validation_us = 0;    ///< joint innovation and batch validation
  double update_us = 0;
  double detection_us = 0;     ///< candidate tracking and corner detection
  double promotion_us = 0;     ///< DI-D parallax tests and promotion
  double total_us = 0;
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

/// The association problem of one frame (the format of `didslam validate`),
/// handed to an optional sink before the update.
template <typename S>
struct AssociationProblemView {
  std::uint32_t frame_index = 0;
  int m = 0;
  const S* g = nullptr;          ///< 2m values
  ConstMatrixView<S> S_joint;    ///< 2m x 2m
};

/// Monocular EKF SLAM with DI-D initialisation, active search and batch
/// validation (Algorithm 1). Capacities come from ConfigT; all storage is
/// inside the object (own it statically in firmware): the engine never
/// allocates, and the same input gives bit-identical output.
///
/// Invariants: features in the state <= N_max, candidates <= their
/// capacity; a full map is not an error (promotion waits for a free slot).
template <typename ConfigT>
class Engine {
 public:
  using Config = ConfigT;
  using Scalar = typename Config::Scalar;
  using S = Scalar;
  static constexpr int kMaxFeatures = Config::kMaxFeatures;
  static constexpr int kMaxCandidates = Config::kMaxCandidates;
  static constexpr int kMaxReferencePoints = kPnPMaxPoints;
  using ProblemSink = void (*)(void* context, const AssociationProblemView<S>& problem);

  Engine() = default;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Algorithm 2, the metric start: PnP from the reference points in the
  /// first frame, the initial state around that pose, each reference point a
  /// feature (anchored at the camera, its patch from the first frame), and
  /// the first DI-D candidates. kInvalidArgument (bad params, null frame,
  /// fewer than 4 or more than kMaxReferencePoints points, more points than
  /// N_max), kNonFinite (NaN in calibration or points), kUnsupportedFormat (a
  /// frame larger than the build's maximum image), kBadData (frame size not
  /// the calibration's), and PnP's kDegenerate, kOutsideImage,
  /// kNotConverged. On failure the engine is left uninitialised.
  Status init(const CameraIntrinsics<S>& calibration, const EngineParams<S>& params,
              const Frame& first_frame, const ReferencePoint<S>* reference_points, int n);

  /// One frame of Algorithm 1: predict, active search, batch validation,
  /// update, map management, DI-D tracking/promotion, detection.
  FrameResult<S> processFrame(const Frame& frame);

  /// Records each frame's association problem (null to stop).
  void setProblemSink(ProblemSink sink, void* context) {
    sink_ = sink;
    sink_context_ = context;
  }

  bool initialised() const { return initialised_; }
  const Filter<Config>& filter() const { return filter_; }
  const CameraModel<S>& camera() const { return camera_; }
  const EngineParams<S>& params() const { return params_; }
  int candidateCount() const { return candidate_count_; }
  /// Stable id of the feature in slot i (ids count up from 0 over the run).
  std::uint32_t featureId(int slot) const { return features_[slot].id; }

 private:
  struct FeatureInfo {
    std::uint32_t id = 0;
    Patch patch;
    std::uint32_t last_matched = 0;  ///< frame of the last validated match
    int rejections = 0;              ///< consecutive validator rejections
    bool visible = false;            ///< predicted inside the image this frame
    Vec2<S> uv = Vec2<S>::Zero();    ///< predicted (or matched) pixel this frame
  };
  struct Candidate {
    Patch patch;
    Vec2<S> uv1 = Vec2<S>::Zero();      ///< pixel when detected
    Vec2<S> uv_last = Vec2<S>::Zero();  ///< pixel in the last tracked frame
    Pose<S> pose1;                      ///< T_WC when detected
    Mat<S, 7, 7> P_pose1 = Mat<S, 7, 7>::Zero();
    std::uint32_t first_frame = 0;
    std::int64_t first_timestamp_ns = 0;
  };

  Status checkFrame(const Frame& frame) const;
  std::int64_t now() const { return params_.clock_ns ? params_.clock_ns() : 0; }
  void searchFeatures(const GreyImageView& image, FrameResult<S>& out);
  void validateAndUpdate(FrameResult<S>& out);
  void manageMap(FrameResult<S>& out);
  void trackAndPromote(const GreyImageView& image, S dt, FrameResult<S>& out);
  int visibleFeatureCount() const;
  S inverseDepthPrior() const;
  bool mayPromote(const Candidate& c, const Pose<S>& now_pose, bool waited) const;
  bool promote(const Candidate& c, const Pose<S>& now_pose, bool waited, S rho_prior);
  void detectCandidates(const GreyImageView& image, FrameResult<S>& out);
  Status addReferenceFeature(const ReferencePoint<S>& ref, const GreyImageView& image);
  Status startFilter(const Pose<S>& pose);
  void removeFeatureAt(int slot);
  void resetTracking();
  void fillResult(FrameResult<S>& out) const;

  Filter<Config> filter_;
  BatchValidator<Config> validator_;
  CornerDetector detector_;
  CameraModel<S> camera_;
  EngineParams<S> params_{};
  FeatureInfo features_[kMaxFeatures];
  Candidate candidates_[kMaxCandidates > 0 ? kMaxCandidates : 1];
  int candidate_count_ = 0;
  Measurement<S> meas_[kMaxFeatures];
  std::uint8_t accepted_[kMaxFeatures] = {};
  Corner corners_[kMaxCandidates > 0 ? kMaxCandidates : 1];
  PixelCoord avoid_[kMaxFeatures + (kMaxCandidates > 0 ? kMaxCandidates : 1)];
  std::uint8_t occupied_[CornerDetector::kMaxCells] = {};
  Pose<S> prev_pose_;  ///< the pose after the previous frame's update
  std::uint32_t frame_index_ = 0;
  std::uint32_t next_id_ = 0;
  std::int64_t last_timestamp_ns_ = 0;
  std::int64_t candidate_wait_ns_ = 0;  ///< candidate_wait_s in nanoseconds
  int frames_without_match_ = 0;
  int detect_start_cell_ = 0;
  bool initialised_ = false;
  ProblemSink sink_ = nullptr;
  void* sink_context_ = nullptr;
};

extern template class Engine<ConfigF>;
extern template class Engine<ConfigD>;

}  // namespace didslam
