// CandidateStore: the DI-D candidates of SPEC §7 and their policy — where
// corners are detected, how each candidate is tracked from frame to frame,
// and when one is promoted into the map (the mathematics of the promotion is
// delayed_init.hpp's).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/delayed_init.hpp>
#include <didslam/engine_params.hpp>
#include <didslam/feature_map.hpp>
#include <didslam/filter.hpp>
#include <didslam/frame_result.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/types.hpp>
#include <didslam/pose.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// At most Config::kMaxCandidates candidates, no heap. The engine calls
/// trackAndPromote() then detect() once a frame, after the map's update.
template <typename ConfigT>
class CandidateStore {
 public:
  using Config = ConfigT;
  using S = typename Config::Scalar;
  static constexpr int kMaxFeatures = Config::kMaxFeatures;
  static constexpr int kMaxCandidates = Config::kMaxCandidates;
  static constexpr int kCapacity = kMaxCandidates > 0 ? kMaxCandidates : 1;
  static constexpr int kPosePacked = 7 * 8 / 2;  ///< scalars of a 7x7 lower triangle

  struct Candidate {
    Patch patch;
    Vec2<S> uv1 = Vec2<S>::Zero();      ///< pixel when detected
    Vec2<S> uv_last = Vec2<S>::Zero();  ///< pixel in the last tracked frame
    Pose<S> pose1;                      ///< T_WC when detected (at uv1's row)
    /// P of T_WC when detected (7x7, symmetric): its lower triangle packed
    /// by columns (packedColumnBase with capacity 7).
    S P_pose1[kPosePacked] = {};
    /// The track at its last power-of-two age (1, 2, 4, ... frames after
    /// first_frame): a third view for the promotion's track test
    /// (EngineParams::promotion_track_px), as the camera centre (3) and the
    /// angles theta, phi of the ray it saw the track on (2): 20 B in float,
    /// so a candidate grows by 16 B. mid_theta NaN while there is none yet
    /// (a candidate promoted on its first tracked frame has none, and is not
    /// tested). Frozen frames are not tracked, so a power-of-two age that
    /// falls on one is skipped and the view is older.
    S mid_centre[3] = {};
    S mid_theta = std::numeric_limits<S>::quiet_NaN(), mid_phi = S(0);
    std::uint32_t first_frame = 0;
    std::int64_t first_timestamp_ns = 0;
  };

  /// What a frame's tracking and promotion needs of the engine.
  struct FrameContext {
    const CameraModel<S>* camera = nullptr;
    const EngineParams<S>* params = nullptr;
    Pose<S> prev_pose;               ///< after the previous frame's update
    std::uint32_t frame = 0;         ///< frame index
    std::int64_t timestamp_ns = 0;
    S dt = S(0);                     ///< seconds since the previous frame
    /// False while the camera sees nothing of the map: a feature promoted
    /// then would be anchored to a dead-reckoned pose (the engine is lost
    /// after lost_unseen_frames of it); candidates are still tracked.
    bool may_promote = true;
  };

  /// Takes params' detector and wait, and empties the store. The
  /// detector's kInvalidArgument for bad detector parameters.
  Status init(const EngineParams<S>& params);

  /// Drops every candidate and restarts the detector's scan (a new start).
  void clear();
  /// Drops every candidate; the scan goes on (a reset of the map).
  void dropAll() { count_ = 0; }
  int count() const { return count_; }

  /// Tracks each candidate around where the current pose puts its first ray
  /// (predictCandidateWindow, trackPatch), drops the lost, the too old and
  /// those whose parallax no third view confirms (promotion_track_px), and
  /// promotes those with enough parallax — or that waited
  /// candidate_wait_s while the map is short of visible features — into a
  /// free slot, at most max_promotions_per_frame. Counts into
  /// out.initialised and times into out.times.
  void trackAndPromote(const GreyImageView& image, const FrameContext& ctx, Filter<Config>& filter,
                       FeatureMap<Config>& map, FrameResult<S>& out);

  /// When the visible features and candidates fall below
  /// min_features_on_screen, detects corners in grid cells holding neither,
  /// each a new candidate seen from the filter's current pose. Counts into
  /// out.detected. The detector works in the filter's borrowed P H^T scratch
  /// (Filter::borrowScratch(), so a pending innovation is dropped) when that
  /// is large enough, in the store's own workspace otherwise.
  /// With EngineParams::pose_clones above 0, a frame that detects
  /// candidates clones its pose into a map slot (FeatureMap::addClone)
  /// while fewer clones than that are held and a slot is free;
  /// trackAndPromote removes a clone once no candidate of its frame is left.
  void detect(const GreyImageView& image, const FrameContext& ctx, Filter<Config>& filter,
              FeatureMap<Config>& map, FrameResult<S>& out);

  /// Metres and radians: the standard deviation a pose clone's copy, and a
  /// feature's anchor on it, get beyond the camera's (so P stays definite in
  /// single precision). Far below any pose error the filter sees: 1 mm and
  /// 1 mrad, 0.5 px at f_x 500.
  static constexpr S kCloneFloor = S(1e-3);

  /// Whether detection borrows the filter's scratch (true at the default and
  /// the firmware capacities) or needs a workspace of its own.
  static constexpr bool kDetectsInFilterScratch =
      CornerDetector::kWorkspaceBytes <= Filter<Config>::kScratchBytes;

  /// Where detect()'s own per-call arrays (the corners found, the pixels to
  /// keep away from, the occupied cells) start in the borrowed scratch: past
  /// the detector's workspace, each at a multiple of its alignment.
  static constexpr std::size_t kCornersOffset = CornerDetector::kWorkspaceBytes;
  static constexpr std::size_t kAvoidOffset =
      kCornersOffset + sizeof(Corner) * std::size_t(kCapacity);
  static constexpr std::size_t kOccupiedOffset =
      kAvoidOffset + sizeof(PixelCoord) * std::size_t(kMaxFeatures + kCapacity);
  static constexpr std::size_t kDetectArraysEnd =
      kOccupiedOffset + std::size_t(CornerDetector::kMaxCells);
  static_assert(CornerDetector::kWorkspaceBytes % alignof(Corner) == 0 &&
                    sizeof(Corner) % alignof(PixelCoord) == 0,
                "the arrays stay aligned in the scratch");
  /// Whether those arrays live in the borrowed scratch too (true at the
  /// default capacities) or in the store.
  static constexpr bool kDetectArraysInFilterScratch =
      kDetectsInFilterScratch && kDetectArraysEnd <= Filter<Config>::kScratchBytes;

 private:
  /// A candidate's pose 1 as the filter knows it now: with the clone of its
  /// detection frame (its slot, -1 when it has none) the detected pose
  /// corrected by the clone's errors, and d q1 / d δθ.
  struct PoseOrigin {
    Pose<S> pose1;
    Mat<S, 4, 3> J_q1_dtheta = Mat<S, 4, 3>::Zero();
    int clone = -1;
  };
  static PoseOrigin poseOrigin(const Candidate& c, const Filter<Config>& filter,
                               const FeatureMap<Config>& map);
  /// The parallax pre-test of promote(), on the same pose 1 (origin).
  bool mayPromote(const Candidate& c, const PoseOrigin& origin, const FrameContext& ctx,
                  const Pose<S>& now_pose, bool waited) const;
  /// dy/dclone (6x6) of a promotion from its pose 1's Jacobian columns; zero
  /// without a clone.
  static Mat6<S> cloneJacobian(const PoseOrigin& o, const Promotion<S>& pr);
  /// P_extra: the pixels' share, and pose 1's stored covariance when it has
  /// no clone (promotionInputCovariance).
  static Mat6<S> inputCovariance(const Candidate& c, const PoseOrigin& o, const Promotion<S>& pr,
                                 S sigma_px);
  /// sigma_D² of a measured inverse depth (fuseInverseDepthPrior).
  static S measuredVariance(const PoseOrigin& o, const Promotion<S>& pr,
                            const Filter<Config>& filter, const Mat6<S>& P_extra);
  /// Removes the clones no candidate refers to any more.
  void removeOrphanClones(Filter<Config>& filter, FeatureMap<Config>& map) const;
  /// What promote() did with a candidate: it joined the map, it stays a
  /// candidate, or its track is of no single point and it goes.
  enum class Outcome : unsigned char { kPromoted, kWaits, kDropped };
  Outcome promote(const Candidate& c, const PoseOrigin& origin, const GreyImageView& image,
                  const FrameContext& ctx, const Pose<S>& now_pose, const Mat4<S>& J_now_q,
                  bool waited, S rho_prior, Filter<Config>& filter, FeatureMap<Config>& map) const;

  CornerDetector detector_;
  Candidate candidates_[kCapacity];
  int count_ = 0;
  std::int64_t wait_ns_ = 0;  ///< candidate_wait_s in nanoseconds
  /// detect()'s per-call arrays when they are not in the borrowed scratch
  /// (one unused entry each otherwise).
  static constexpr int kOwnCorners = kDetectArraysInFilterScratch ? 1 : kCapacity;
  static constexpr int kOwnAvoid = kDetectArraysInFilterScratch ? 1 : kMaxFeatures + kCapacity;
  static constexpr int kOwnCells = kDetectArraysInFilterScratch ? 1 : CornerDetector::kMaxCells;
  Corner own_corners_[kOwnCorners];
  PixelCoord own_avoid_[kOwnAvoid];
  std::uint8_t own_occupied_[kOwnCells] = {};
  /// The detector's workspace when the filter's scratch is too small (one
  /// unused entry otherwise).
  static constexpr int kOwnWorkspaceCells = kDetectsInFilterScratch ? 1 : CornerDetector::kMaxCells;
  CornerDetector::CellCorner own_workspace_[kOwnWorkspaceCells];
  int detect_start_cell_ = 0;
};

extern template class CandidateStore<ConfigF>;
extern template class CandidateStore<ConfigD>;

}  // namespace didslam
