// Engine: Algorithm 1 of the paper end to end — grey frames in, poses out
// (SPEC §4, §7–§10). The virtual sensor.
#pragma once

#include <cstdint>
#include <limits>

#include <didslam/active_search.hpp>
#include <didslam/camera_model.hpp>
#include <didslam/candidate_tracker.hpp>
#include <didslam/config.hpp>
#include <didslam/candidate_store.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/engine_params.hpp>
#include <didslam/feature_map.hpp>
#include <didslam/filter.hpp>
#include <didslam/frame_result.hpp>
#include <didslam/image.hpp>
#include <didslam/noise_adaptation.hpp>
#include <didslam/patch.hpp>
#include <didslam/pnp.hpp>
#include <didslam/pose.hpp>
#include <didslam/relocalisation_map.hpp>
#include <didslam/status.hpp>
#include <didslam/validation.hpp>

namespace didslam {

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
  /// The validator, sized for the pairs a frame can hand it: one per feature
  /// (Config::kMaxMeasurements = N_max), not the standalone M_max; without a
  /// matrix of its own (16 KiB at N_max 32): it works in the end of the
  /// filter's P H^T scratch (Filter::lendScratchDuringInnovation).
  using Validator = BatchValidator<Config, Config::kMaxMeasurements, false>;
  static_assert(Validator::kRows == Filter<Config>::kMaxRows,
                "the validator takes every row of the filter's joint innovation");
  static_assert(sizeof(typename Config::Scalar) * Validator::matrixScalars(Validator::kMaxPairs) <=
                    Filter<Config>::kScratchBytes,
                "the filter's scratch holds the validator's matrix");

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
  int candidateCount() const { return candidates_.count(); }
  /// Stable id of the feature in slot i (ids count up from 0 over the run).
  std::uint32_t featureId(int slot) const { return map_[slot].id; }
  /// The filter's features that are points: its slots less the pose clones.
  int mapFeatureCount() const {
    return filter_.featureCount() - map_.cloneCount(filter_.featureCount());
  }
  /// Whether slot i holds a pose clone (EngineParams::pose_clones), not a
  /// point: its six values are a past pose's errors.
  bool isPoseClone(int slot) const { return map_[slot].clone; }
  /// The world points a lost engine searches for (SPEC §8a).
  const RelocalisationMap<Config>& relocalisationMap() const { return reloc_map_; }
  /// Lost and searching the relocalisation map each frame.
  bool relocalising() const { return relocalising_; }

 private:
  Status checkFrame(const Frame& frame) const;
  std::int64_t now() const { return params_.clock_ns ? params_.clock_ns() : 0; }
  typename CandidateStore<Config>::FrameContext frameContext(S dt) const;
  void searchFeatures(const GreyImageView& image, bool frozen, FrameResult<S>& out);
  const Patch& currentTemplate(int i, const Pose<S>& pose, Patch& rolled) const;
  void measureAndUpdate(const GreyImageView& image, S dt, bool frozen, FrameResult<S>& out);
  bool validateAndUpdate(FrameResult<S>& out, bool apply_unsupported);
  void updateTrackingState(FrameResult<S>& out);
  void resetTracking();
  void clearLossCounters();
  void keepForRelocalisation(int slot);
  bool giveUpMap();
  int makeRoom();
  void relocaliseFrame(const GreyImageView& image, FrameResult<S>& out);
  Status restartFrom(const RelocalisationResult<S>& found, const GreyImageView& image);
  void fillResult(FrameResult<S>& out) const;

  Filter<Config> filter_;
  Validator validator_;
  CameraModel<S> camera_;
  EngineParams<S> params_{};
  FeatureMap<Config> map_;               // SPEC §8
  CandidateStore<Config> candidates_;    // SPEC §7
  RelocalisationMap<Config> reloc_map_;  // SPEC §8a
  Measurement<S> meas_[kMaxFeatures];
  std::uint8_t accepted_[kMaxFeatures] = {};
  Pose<S> prev_pose_;  ///< the pose after the previous frame's update
  std::uint32_t frame_index_ = 0;
  std::int64_t last_timestamp_ns_ = 0;
  std::uint64_t last_signature_ = 0;  ///< of the previous frame's image (frozen frames)
  int frames_without_match_ = 0;
  int frames_unseen_ = 0;  ///< frames in a row with no map feature in view nor accepted
  // The median search sigma of the last frame with accepted matches (px);
  // infinite until there is one (see EngineParams::lost_sigma_growth).
  float supported_sigma_px_ = std::numeric_limits<float>::infinity();
  NoiseAdaptation<S> noise_;  ///< EngineParams::noise_memory
  std::uint32_t reloc_attempts_ = 0;  ///< seeds each attempt's RANSAC samples
  bool relocalising_ = false;
  bool initialised_ = false;
  ProblemSink sink_ = nullptr;
  void* sink_context_ = nullptr;
};

extern template class Engine<ConfigF>;
extern template class Engine<ConfigD>;

}  // namespace didslam
