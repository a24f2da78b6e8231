// Algorithm 1: the per-frame loop of DI-D monocular EKF SLAM with batch
// validation, and Algorithm 2, its metric start. The map (SPEC §8), the
// candidates (§7) and the initial state (§9) have files of their own.
#include <didslam/engine.hpp>
#include <didslam/metric_start.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/relocalisation.hpp>
#include <didslam/state_layout.hpp>

#include <algorithm>
#include <cmath>

namespace didslam {

namespace {

constexpr std::int64_t kMaxShare = 1 << 30;  // a feature's share of the budget fits an int
/// Radians (5 degrees): below it a feature's stored patch is matched as it
/// is; ZNCC of a corner patch (11 pixels by default) barely drops at that
/// turn, and the resampled source comes from a later frame than the patch.
constexpr float kRollToResample = 0.0873f;
/// Rejections that outvote the accepted pairs of a frame (two against one
/// is noise; on the real sequences three or more against fewer occur only
/// once an estimate diverged, and in two frames of the checkerboard's).
constexpr int kMinRejectedMajority = 3;

/// A signature of a frame: FNV-1a over every kSignatureStep-th pixel of every
/// kSignatureStep-th row (1/64 of the pixels: ~17 k instructions at
/// 752x480). Two frames of a live sensor differ there by noise alone; the
/// same signature means the source handed the same image again (a frozen
/// driver, a stalled DMA), which is no measurement.
constexpr int kSignatureStep = 8;
std::uint64_t frameSignature(const GreyImageView& image) {
  std::uint64_t h = 1469598103934665603ull;
  for (int y = 0; y < image.height; y += kSignatureStep) {
    const std::uint8_t* row = image.row(y);
    for (int x = 0; x < image.width; x += kSignatureStep) {
      h ^= row[x];
      h *= 1099511628211ull;
    }
  }
  return h;
}

/// Relocalisation works in the filter's P H^T scratch, idle while lost; a
/// build whose scratch is too small for it resets as before (SPEC §8a).
template <typename C>
constexpr bool relocalisesInScratch() {
  return relocalisationWorkspaceBytes<C>() <= Filter<C>::kScratchBytes &&
         RelocalisationMap<C>::kCapacity > 0;
}

}  // namespace

template <typename C>
Status Engine<C>::checkFrame(const Frame& frame) const {
  const GreyImageView& im = frame.image;
  if (!im.valid()) return Status::kInvalidArgument;
  if (im.width > C::kMaxImageWidth || im.height > C::kMaxImageHeight)
    return Status::kUnsupportedFormat;
  if (camera_.valid() &&
      (im.width != camera_.intrinsics().width || im.height != camera_.intrinsics().height))
    return Status::kBadData;
  return Status::kOk;
}

template <typename C>
Status Engine<C>::init(const CameraIntrinsics<S>& calibration, const EngineParams<S>& params,
                       const Frame& first_frame, const ReferencePoint<S>* refs, int n) {
  initialised_ = false;
  if (!paramsValid(params)) return Status::kInvalidArgument;
  if (refs == nullptr || n < kPnPMinPoints || n > kMaxReferencePoints || n > kMaxFeatures)
    return Status::kInvalidArgument;
  for (int j = 0; j < n; ++j)
    if (!refs[j].X_W.allFinite() || !refs[j].uv.allFinite()) return Status::kNonFinite;
  Status st = camera_.init(calibration);
  if (st != Status::kOk) return st;
  params_ = params;
  st = checkFrame(first_frame);
  if (st != Status::kOk) return st;
  st = validator_.configure(params.validation);
  if (st != Status::kOk) return st;
  st = candidates_.init(params);
  if (st != Status::kOk) return st;

  st = startMetric(camera_, params, refs, n, first_frame.image, filter_, map_, &prev_pose_);
  if (st != Status::kOk) return st;  // Algorithm 2
  frame_index_ = 0;
  clearLossCounters();
  reloc_map_.clear();
  reloc_attempts_ = 0;
  relocalising_ = false;
  last_timestamp_ns_ = first_frame.timestamp_ns;
  last_signature_ = frameSignature(first_frame.image);
  FrameResult<S> scratch;
  candidates_.detect(first_frame.image, frameContext(S(0)), filter_, map_, scratch);
  initialised_ = true;
  return Status::kOk;
}

template <typename C>
typename CandidateStore<C>::FrameContext Engine<C>::frameContext(S dt) const {
  return {&camera_, &params_, prev_pose_, frame_index_, last_timestamp_ns_, dt};
}

template <typename C>
void Engine<C>::searchFeatures(const GreyImageView& image, bool frozen, FrameResult<S>& out) {
  // Algorithm 5 for every feature: predict h_i (Eq. 8–9), then S_i (Eq. 10)
  // and search the ellipse. Features whose projection fails or leaves the image are
  // simply not visible this frame (they age). All are predicted first, so
  // that the frame's search budget is shared among the visible ones.
  const S margin = S(Patch::kHalf + 1);
  const std::int64_t t0 = now();
  int n_visible = 0;
  out.searched = 0;  // a widened second search counts afresh
  for (int i = 0; i < filter_.featureCount(); ++i) {
    typename FeatureMap<C>::Entry& f = map_[i];
    f.visible = false;
    if (f.clone) continue;  // a pose clone, not a point (SPEC §7)
    Measurement<S>& mi = meas_[n_visible];
    if (filter_.predictMeasurement(i, camera_, mi) != Status::kOk) continue;
    if (!camera_.inImage(mi.h, margin)) continue;
    f.visible = true;
    f.uv = mi.h;
    mi.sigma_px = Vec2<S>::Constant(params_.sigma_px);
    ++n_visible;
  }
  out.predicted = n_visible;
  // Bounded cost (SPEC §4): a large ellipse is searched coarse-to-fine, and
  // the frame's search.budget_windows is shared: each feature may use what is
  // left per feature still to search (not searched past its largest stride).
  ActiveSearchParams<S> asp = params_.search;
  const Pose<S> pose_now = filter_.pose();
  std::int64_t used = 0, t_search = 0;
  int m = 0;
  float sigma_px[kMaxFeatures];
  for (int k = 0; k < n_visible; ++k) {
    const std::int64_t share = (params_.search.budget_windows - used) / (n_visible - k);
    asp.max_search_area_px =
        std::fmin(params_.search.max_search_area_px, S(std::min(share, kMaxShare)));
    const Measurement<S> mk = meas_[k];  // m <= k: the matched are compacted in place
    typename FeatureMap<C>::Entry& f = map_[mk.feature];
    // S_i (Eq. 10) of this search, from the filter, which no search changes.
    const Mat2<S> S_k = filter_.measurementCovariance(mk);
    sigma_px[k] = float(std::sqrt(std::fmax(S(0.5) * S_k.trace(), S(0))));
    if (frozen) continue;  // the previous image again: nothing new to match
    const std::int64_t a = now();
    Patch rolled;
    const Patch& tmpl = currentTemplate(mk.feature, pose_now, rolled);
    PatchMatch<S> match;
    const Status st = asp.max_search_area_px >= S(1)
                          ? activeSearch<S>(tmpl, image, mk.h, S_k, asp, match)
                          : Status::kCapacityExceeded;
    t_search += now() - a;
    used += match.evaluated;
    if (st != Status::kOk || match.outcome == MatchOutcome::kAreaTooLarge) continue;
    ++out.searched;
    if (match.outcome != MatchOutcome::kMatched) continue;
    meas_[m] = mk;
    meas_[m].z = match.z;
    f.uv = match.z;
    ++m;
  }
  out.matched = m;
  out.search_windows += used;  // a widened frame's two searches, each within the budget
  if (n_visible > 0) {
    std::nth_element(sigma_px, sigma_px + n_visible / 2, sigma_px + n_visible);
    out.search_sigma_px = sigma_px[n_visible / 2];
  }
  // Added, so a frame searched twice (measureAndUpdate) reports both.
  const float search_us = stageMicroseconds(0, t_search);
  out.times.search_us += search_us;
  out.times.measurement_us += stageMicroseconds(t0, now()) - search_us;
}

template <typename C>
const Patch& Engine<C>::currentTemplate(int i, const Pose<S>& pose, Patch& rolled) const {
  // The patch as the camera sees it now: once the image around the feature
  // has turned by kRollToResample or more since the feature entered the map,
  // its source resampled by that turn (an 11-pixel patch no longer
  // correlates with its own view rolled by a few tens of degrees).
  const typename FeatureMap<C>::Entry& f = map_[i];
  if (!f.source.valid()) return f.patch;
  using L = StateLayout;
  const Vec6<S> y = filter_.feature(i);
  const Vec3<S> d_W = y(L::kRho) * (y.template segment<3>(L::kAnchor) - pose.r_WC) +
                      rayDirection<S>(y(L::kTheta), y(L::kPhi), nullptr, nullptr);  // k of Eq. 8
  S roll = S(0);
  if (imageRoll(camera_, f.q_source, pose.q_WC, d_W, roll) != Status::kOk) return f.patch;
  if (!(std::fabs(roll) >= S(kRollToResample))) return f.patch;
  return f.source.rotated(float(roll), rolled) == Status::kOk ? rolled : f.patch;
}

template <typename C>
void Engine<C>::measureAndUpdate(const GreyImageView& image, S dt, bool frozen,
                                 FrameResult<S>& out) {
  searchFeatures(image, frozen, out);  // Algorithm 5
  // The sudden start or stop of a turn, which the constant-velocity prior
  // cannot foresee, leaves most features outside their ellipses, or finds
  // look-alikes inside them that the validator throws out. Rather than
  // lose the track, the frame is searched once more with the prediction
  // widened by widen_noise_factor (EngineParams; beyond the paper).
  // (Not after a failed prediction: there is no prediction to widen.)
  const bool may_widen = Config::kFastMotion && !frozen && out.filter_status == Status::kOk &&
                         params_.widen_match_fraction > S(0) &&
                         out.predicted >= params_.min_predicted_for_support;
  if (may_widen) {
    const bool few = S(out.matched) < params_.widen_match_fraction * S(out.predicted);
    if (!few && validateAndUpdate(out, false)) return;  // supported: updated
    const S k = params_.widen_noise_factor;
    const S extra = std::sqrt(std::fmax(k * k - S(1), S(0)));
    const MotionNoise<S> noise = noise_.noise(
        MotionNoise<S>{params_.sigma_a, params_.sigma_alpha}, params_.noise_max_factor);
    if (filter_.addMotionNoise(dt, MotionNoise<S>{noise.sigma_a * extra,
                                                  noise.sigma_alpha * extra}) == Status::kOk) {
      out.widened = true;
      searchFeatures(image, frozen, out);
    }
  }
  validateAndUpdate(out, true);  // Algorithm 8 (or JCBB, IC, none), Eq. 11–14
}

template <typename C>
bool Engine<C>::validateAndUpdate(FrameResult<S>& out, bool apply_unsupported) {
  // Returns false, with nothing applied and nothing recorded, when the
  // frame is unsupported and apply_unsupported is false (measureAndUpdate
  // then searches it again); else true. The verdict's fields are this
  // call's alone (a widened frame reports its second).
  out.rejected = 0;
  out.validator_evaluated = 0;
  out.validator_budget_hit = false;
  out.unsupported = false;
  const int m = out.matched;
  if (m == 0) {
    out.unsupported = out.predicted >= params_.min_predicted_for_support;
    return apply_unsupported || !out.unsupported;
  }
  const std::int64_t t0 = now();
  Status st = filter_.computeInnovation(meas_, m);
  ValidationResult<S> vr;
  if (st == Status::kOk)
    st = validator_.validate(params_.validator, filter_.innovationCovariance(),
                             filter_.innovation(), accepted_, &vr,
                             filter_.lendScratchDuringInnovation(Validator::matrixScalars(m)));
  const std::int64_t t1 = now();
  out.times.validation_us += stageMicroseconds(t0, t1);
  if (st != Status::kOk) {
    // A bad joint S (or a validator error) skips the update: the frame is
    // prediction only, the filter unchanged (SPEC §6 recovery).
    out.filter_status = st;
    out.matched = 0;
    return true;
  }
  out.rejected = vr.r;
  out.validator_evaluated = vr.evaluated;
  out.validator_budget_hit = vr.budget_hit;
  const int accepted = m - vr.r;
  // The frame does not support the estimate when few of the features it
  // should see are accepted, or when the validator rejects most of what was
  // found (three or more against fewer: a diverged or shaken estimate).
  out.unsupported = (out.predicted >= params_.min_predicted_for_support &&
                     S(accepted) < params_.min_support_fraction * S(out.predicted)) ||
                    (vr.r > accepted && vr.r >= kMinRejectedMajority);
  if (out.unsupported && !apply_unsupported) return false;
  if (sink_)  // the problem the frame's verdict is of (after a widened search, the second)
    sink_(sink_context_, AssociationProblemView<S>{frame_index_, m, filter_.innovation(),
                                                   filter_.innovationCovariance()});
  const bool update = accepted > 0 && !out.unsupported;
  if (update) {
    st = filter_.update(accepted_);
    if (st != Status::kOk) out.filter_status = st;
  }
  out.times.update_us += stageMicroseconds(t1, now());
  // An unsupported frame's verdicts say nothing of single features (a shake
  // rejects them all): their rejection counts stay as they were, so the map
  // that is kept for relocalisation is not aged out by it.
  if (!out.unsupported)
    map_.recordValidation(meas_, accepted_, m, update && st == Status::kOk, frame_index_);
  return true;
}

template <typename C>
void Engine<C>::updateTrackingState(FrameResult<S>& out) {
  // SPEC §10: degraded for a frame without an accepted match, a skipped
  // update or a time gap.
  const int accepted = out.unsupported ? 0 : out.matched - out.rejected;
  if (accepted > 0) {
    frames_without_match_ = 0;
    supported_sigma_px_ = out.search_sigma_px;
  } else if (mapFeatureCount() > 0) {
    ++frames_without_match_;
  }
  if (accepted > 0 || out.predicted > 0) {
    frames_unseen_ = 0;
  } else if (mapFeatureCount() > 0) {
    ++frames_unseen_;
  }
  // With relocalisation, lost as soon as the estimate is unsupported: no
  // accepted match while the prediction no longer places the features
  // within lost_sigma_growth of where the last supported frame did and
  // within lost_sigma_px (SPEC §8a), or nothing of the map has been in view
  // for lost_unseen_frames, or lost_frames frames without one.
  const bool relocalises = params_.relocalisation.enabled && relocalisesInScratch<C>();
  const float sigma_limit = std::fmax(float(params_.lost_sigma_growth) * supported_sigma_px_,
                                      float(params_.lost_sigma_px));
  const bool unsupported =
      accepted == 0 && mapFeatureCount() > 0 &&
      (out.search_sigma_px > sigma_limit || frames_unseen_ >= params_.lost_unseen_frames ||
       frames_without_match_ >= params_.lost_frames);
  if (relocalises && unsupported && giveUpMap()) {
    out.state = TrackingState::kLost;
  } else if (frames_without_match_ >= 2 * params_.lost_frames) {
    // Without relocalisation, or with too few points kept to check a pose
    // by: mapping restarts at the last pose (SPEC §10).
    resetTracking();
    out.state = TrackingState::kReset;
  } else if (frames_without_match_ >= params_.lost_frames || (relocalises && unsupported)) {
    out.state = TrackingState::kLost;
  } else if (accepted == 0 || out.filter_status != Status::kOk || out.time_gap) {
    out.state = TrackingState::kDegraded;
  }
}

template <typename C>
void Engine<C>::clearLossCounters() {
  // A new start (init, reset, relocalisation): no frame without a match yet,
  // and no supported sigma to compare with until the first accepted match.
  frames_without_match_ = 0;
  frames_unseen_ = 0;
  supported_sigma_px_ = std::numeric_limits<float>::infinity();
  noise_.clear();  // the motion restarts at rest: no acceleration seen yet
}

template <typename C>
void Engine<C>::resetTracking() {
  // Keep the pose and its covariance, forget the map and the motion: mapping
  // restarts from DI-D candidates at the last estimate.
  const Pose<S> pose = filter_.pose();
  const CameraState<S> xv = cameraStateAtRest(pose);
  if (filter_.reset(xv, resetCameraCovariance<S>(pose.q_WC, filter_.poseCovariance(), params_)) !=
      Status::kOk)
    static_cast<void>(filter_.reset(xv, initialCameraCovariance<S>(pose, params_)));
  candidates_.dropAll();
  clearLossCounters();
}

template <typename C>
void Engine<C>::keepForRelocalisation(int slot) {
  // A feature leaving the state joins the relocalisation map when its
  // position is known to max_relative_sigma of its distance (SPEC §8a):
  // X = anchor + m(theta, phi) / rho and its covariance J P_yy J^T.
  if (map_[slot].clone) return;
  const Vec6<S> y = filter_.feature(slot);
  Vec3<S> X_W;
  Mat<S, 3, 6> J;
  if (inverseDepthToEuclidean<S>(y, X_W, &J) != Status::kOk) return;
  const int base = StateLayout::feature(slot);
  const ConstSymmetricView<S> P = filter_.P();
  Mat6<S> P_yy;
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) P_yy(r, c) = P(base + r, base + c);
  const S sigma = std::sqrt(std::fmax((J * P_yy * J.transpose()).trace(), S(0)));
  const S distance = (X_W - filter_.pose().r_WC).norm();
  if (!(sigma <= params_.relocalisation.max_relative_sigma * distance)) return;
  static_cast<void>(reloc_map_.keep(X_W, sigma, map_[slot].patch, map_[slot].id, frame_index_));
}

template <typename C>
int Engine<C>::makeRoom() {
  // SPEC §8: a map full of features out of view leaves no slot for the
  // scene in view — a turning camera leaves its features behind faster than
  // they age out (tum_fr1_rpy turns away from all 32 within a second and saw
  // nothing for 11 frames). When the map is full and short of features in
  // view while candidates wait, this frame's promotions get room from the
  // features out of view validated longest ago; those well known are kept
  // for relocalisation, as when they age out.
  // Only features out of view for kUnseenToMakeRoom frames or more: one
  // that left the view a frame ago may be back the next (and with N_max 16
  // against min_features_on_screen 20, the MCU build is always short).
  // With a pose clone still to be had, one slot more: this frame's detection
  // clones its pose there (after the promotions), or its candidates would
  // enter the map with pose 1's covariance independent of the camera
  // (EngineParams::pose_clones).
  constexpr std::uint32_t kUnseenToMakeRoom = 5;
  const int promotions =
      candidates_.count() > 0
          ? (params_.max_promotions_per_frame > 0 ? params_.max_promotions_per_frame : 2)
          : 0;
  const int clone =
      map_.cloneCount(filter_.featureCount()) < params_.pose_clones ? 1 : 0;
  const int wanted = promotions + clone;
  int removed = 0;
  while (kMaxFeatures - filter_.featureCount() < wanted &&
         map_.visibleCount(filter_.featureCount()) < params_.min_features_on_screen) {
    const int slot = map_.longestUnseen(filter_.featureCount());
    if (slot < 0 || frame_index_ - map_[slot].last_matched < kUnseenToMakeRoom) break;
    keepForRelocalisation(slot);  // ageOut has already removed the rejected
    if (map_.removeAt(filter_, slot) != Status::kOk) break;
    ++removed;
  }
  return removed;
}

template <typename C>
bool Engine<C>::giveUpMap() {
  // Lost: what the map knows well goes to the relocalisation map, and every
  // later frame searches it until a pose is found (relocaliseFrame) — when
  // it holds enough points for a pose to be checked by; else the engine
  // goes on as without relocalisation (lost, then reset).
  for (int i = 0; i < filter_.featureCount(); ++i) keepForRelocalisation(i);
  if (reloc_map_.count() < params_.relocalisation.min_inliers) return false;
  resetTracking();  // the filter at the last pose, no features, no candidates
  relocalising_ = true;
  reloc_attempts_ = 0;  // each loss starts near the last pose
  return true;
}

template <typename C>
Status Engine<C>::restartFrom(const RelocalisationResult<S>& found, const GreyImageView& image) {
  // The metric start of SPEC §9 with map points in place of the marker: the
  // filter at rest at the relocalised pose, each inlier a feature anchored
  // there, its uncertainty the larger of the reference points' and its own
  // when kept, its patch cut from this frame. The map's ids keep counting.
  const Pose<S> T = found.T_WC;
  const int n = std::min(found.n_inliers, kMaxFeatures);
  S sigma[kPnPMaxPoints];
  for (int k = 0; k < n; ++k)
    sigma[k] = std::fmax(params_.sigma_reference_m, reloc_map_[found.slots[k]].sigma_m);
  CameraCovariance<S> P0;
  Status st = solvedCameraCovariance<S>(camera_, T, found.inliers, sigma, n, params_, &P0);
  if (st != Status::kOk) return st;
  st = filter_.reset(cameraStateAtRest(T), P0);
  if (st != Status::kOk) return st;
  for (int k = 0; k < n; ++k) {
    const int slot = found.slots[k];
    Vec6<S> y;
    Mat<S, 6, 13> J_y_xv;
    Mat6<S> P_extra;
    if (referenceFeature<S>(T.r_WC, found.inliers[k].X_W, sigma[k], y, J_y_xv, P_extra) !=
        Status::kOk)
      continue;
    Patch patch;
    const Vec2<S> uv = found.inliers[k].uv;
    // Rounded in S: no double software per frame on a single-precision FPU.
    if (patch.extract(image, int(std::floor(uv(0) + S(0.5))), int(std::floor(uv(1) + S(0.5)))) !=
        Status::kOk)
      continue;
    if (map_.add(filter_, y, J_y_xv, P_extra, patch, image, T.q_WC, uv, frame_index_) !=
        Status::kOk)
      continue;
    reloc_map_.rebind(slot, map_[filter_.featureCount() - 1].id);
  }
  return filter_.featureCount() >= kPnPMinPoints ? Status::kOk : Status::kNotFound;
}

template <typename C>
void Engine<C>::relocaliseFrame(const GreyImageView& image, FrameResult<S>& out) {
  // SPEC §8a. The pose stays the last estimate while lost, reported as lost.
  out.state = TrackingState::kLost;
  RelocalisationResult<S> found;
  const Status st = relocalise<C>(camera_, params_.detector, reloc_map_, image, filter_.pose(),
                                  params_.relocalisation, reloc_attempts_++,
                                  filter_.borrowScratch(), Filter<C>::kScratchBytes, &found);
  out.reloc_pairs = found.pairs;
  if (st != Status::kOk) {
    // Not found: stay lost and try the next frame. Any other status is an
    // error of the attempt itself (its workspace, its detector): reported.
    if (st != Status::kNotFound) out.filter_status = st;
    return;
  }
  const Pose<S> lost_pose = filter_.pose();
  const Mat<S, 7, 7> lost_covariance = filter_.poseCovariance();
  if (restartFrom(found, image) != Status::kOk) {
    // Too few inliers became features: stay lost where the engine was.
    static_cast<void>(filter_.reset(cameraStateAtRest(lost_pose),
                                    resetCameraCovariance<S>(lost_pose.q_WC, lost_covariance,
                                                             params_)));
    return;
  }
  out.reloc_inliers = found.n_inliers;
  relocalising_ = false;
  clearLossCounters();
  out.state = TrackingState::kRelocalised;
}

template <typename C>
void Engine<C>::fillResult(FrameResult<S>& out) const {
  out.pose = filter_.pose();
  out.pose_covariance = filter_.poseCovariance();
  const CameraState<S> xv = filter_.cameraState();
  out.v_W = xv.template segment<3>(StateLayout::kV);
  out.w_C = xv.template segment<3>(StateLayout::kW);
  out.features = mapFeatureCount();
  out.candidates = candidates_.count();
  out.frame_index = frame_index_;
}

template <typename C>
FrameResult<typename C::Scalar> Engine<C>::processFrame(const Frame& frame) {
  FrameResult<S> out;
  out.timestamp_ns = frame.timestamp_ns;
  if (!initialised_) {
    out.status = Status::kBadState;
    out.state = TrackingState::kLost;
    return out;
  }
  out.status = checkFrame(frame);
  if (out.status == Status::kOk && frame.timestamp_ns <= last_timestamp_ns_)
    out.status = Status::kBadData;  // a repeated or backwards time stamp
  if (out.status != Status::kOk) {
    fillResult(out);
    out.state = relocalising_ ? TrackingState::kLost : TrackingState::kDegraded;
    return out;
  }
  const std::int64_t t_start = now();
  S dt = S(frame.timestamp_ns - last_timestamp_ns_) * S(1e-9);  // no double per frame
  last_timestamp_ns_ = frame.timestamp_ns;
  ++frame_index_;
  if (dt > params_.max_gap_s) {
    // A huge gap: the old velocity says nothing about where the camera is
    // now. Forget it and predict over at most max_gap_s.
    out.time_gap = true;
    static_cast<void>(filter_.resetVelocities(params_.sigma_v0, params_.sigma_w0));
    dt = params_.max_gap_s;
  }

  // A frame identical to the previous one (at the signature's pixels) is
  // predicted through, not measured: no match, no candidate tracked on it,
  // no relocalisation from it (a covered lens's black frames cost nothing).
  const std::uint64_t signature = frameSignature(frame.image);
  out.frozen = signature == last_signature_;
  last_signature_ = signature;
  if (relocalising_) {
    out.state = TrackingState::kLost;
    if (!out.frozen) relocaliseFrame(frame.image, out);
    if (!relocalising_) candidates_.detect(frame.image, frameContext(dt), filter_, map_, out);
    fillResult(out);
    prev_pose_ = out.pose;
    out.times.total_us = stageMicroseconds(t_start, now());
    return out;
  }

  // Prediction (Eq. 5–7), with the process noise the last updates asked for.
  const bool adapts = Config::kFastMotion && params_.noise_memory > S(0);
  const MotionNoise<S> noise =
      adapts
          ? noise_.noise(MotionNoise<S>{params_.sigma_a, params_.sigma_alpha},
                         params_.noise_max_factor)
          : MotionNoise<S>{params_.sigma_a, params_.sigma_alpha};
  const Status pst = filter_.predict(dt, noise);
  if (pst != Status::kOk) out.filter_status = pst;
  const CameraState<S> predicted = filter_.cameraState();
  out.times.prediction_us = stageMicroseconds(t_start, now());

  measureAndUpdate(frame.image, dt, out.frozen, out);  // Algorithm 5, then 8 and Eq. 11–14
  // Only a frame whose update was applied says what the impulses were.
  if (adapts && !out.unsupported && out.matched > out.rejected &&
      out.filter_status == Status::kOk) {
    const CameraState<S> updated = filter_.cameraState();
    using L = StateLayout;
    noise_.observe(predicted.template segment<3>(L::kV), predicted.template segment<3>(L::kW),
                   updated.template segment<3>(L::kV), updated.template segment<3>(L::kW), dt,
                   params_.noise_memory);
  }
  for (int i = 0; i < filter_.featureCount(); ++i) {
    // Those about to age out unrejected are kept for relocalisation (§8a).
    const typename FeatureMap<C>::Entry& f = map_[i];
    if (frame_index_ - f.last_matched > std::uint32_t(params_.age_max) &&
        f.rejections < params_.reject_max)
      keepForRelocalisation(i);
  }
  out.removed = map_.ageOut(filter_, frame_index_, params_.age_max, params_.reject_max);  // §8
  auto ctx = frameContext(dt);
  ctx.may_promote = out.predicted > 0 || mapFeatureCount() == 0;
  if (!out.frozen) {
    if (ctx.may_promote) out.removed += makeRoom();
    candidates_.trackAndPromote(frame.image, ctx, filter_, map_, out);  // Algorithm 7
    candidates_.detect(frame.image, ctx, filter_, map_, out);           // SPEC §7
  }

  updateTrackingState(out);
  fillResult(out);
  prev_pose_ = out.pose;
  out.times.total_us = stageMicroseconds(t_start, now());
  return out;
}

template class Engine<ConfigF>;
template class Engine<ConfigD>;

}  // namespace didslam
