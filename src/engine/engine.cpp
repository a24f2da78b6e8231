// Algorithm 1: the per-frame loop of DI-D monocular EKF SLAM with batch
// validation, and Algorithm 2, its metric start.
#include <didslam/delayed_init.hpp>
#include <didslam/engine.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/rotation.hpp>

#include <algorithm>
#include <cmath>

namespace didslam {

namespace {

using L = StateLayout;

template <typename S>
bool positiveFinite(S v) {
  return std::isfinite(v) && v > S(0);
}

template <typename S>
bool paramsValid(const EngineParams<S>& p) {
  const S positive[] = {p.sigma_a, p.sigma_alpha, p.sigma_px, p.sigma_r0, p.sigma_q0, p.sigma_v0,
                        p.sigma_w0, p.sigma_reference_m, p.candidate_min_depth_m, p.candidate_wait_s,
                        p.depth_prior_m, p.rho_prior_ratio, p.chi2_search, p.n_sigma,
                        p.max_search_area_px, p.alpha_min, p.b_min, p.max_gap_s};
  for (S v : positive)
    if (!positiveFinite(v)) return false;
  return std::isfinite(p.tau_ncc) && p.tau_ncc >= -1.0f && p.tau_ncc <= 1.0f &&
         std::isfinite(p.tau_track) && p.tau_track >= -1.0f && p.tau_track <= 1.0f &&
         p.track_half_window_px >= 1 && p.track_half_window_px <= TrackParams::kMaxHalfWindow_px &&
         p.candidate_max_age >= 1 && p.max_promotions_per_frame >= 0 &&
         p.min_features_on_screen >= 0 && p.age_max >= 1 && p.reject_max >= 1 && p.lost_frames >= 1;
}

double microseconds(std::int64_t a_ns, std::int64_t b_ns) { return double(b_ns - a_ns) * 1e-3; }

int roundPx(double v) { return int(std::floor(v + 0.5)); }

}  // namespace

const char* toString(TrackingState state) {
  switch (state) {
    case TrackingState::kOk: return "ok";
    case TrackingState::kDegraded: return "degraded";
    case TrackingState::kLost: return "lost";
    case TrackingState::kReset: return "reset";
  }
  return "unknown";
}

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
Status Engine<C>::startFilter(const Pose<S>& pose) {
  // x_v = [r, q, 0, 0]; P0 diagonal in r, v, w, and for q the image of a
  // rotation-vector error of sigma_q0 per axis through q ⊗ q(e), plus a tiny
  // multiple of q q^T so that the 13x13 block is definite.
  CameraState<S> xv = CameraState<S>::Zero();
  xv.template segment<3>(L::kR) = pose.r_WC;
  xv.template segment<4>(L::kQ) = pose.q_WC;
  CameraCovariance<S> P0 = CameraCovariance<S>::Zero();
  const S sr = params_.sigma_r0, sq = params_.sigma_q0, sv = params_.sigma_v0,
          sw = params_.sigma_w0;
  const Mat<S, 4, 3> J_q_e = quatLeft<S>(pose.q_WC).template rightCols<3>() * S(0.5);
  P0.template block<4, 4>(L::kQ, L::kQ) =
      J_q_e.lazyProduct(J_q_e.transpose()) * (sq * sq) +
      pose.q_WC.lazyProduct(pose.q_WC.transpose()) * (S(1e-3) * sq * sq);
  for (int i = 0; i < 3; ++i) {
    P0(L::kR + i, L::kR + i) = sr * sr;
    P0(L::kV + i, L::kV + i) = sv * sv;
    P0(L::kW + i, L::kW + i) = sw * sw;
  }
  P0 = (P0 + P0.transpose()).eval() * S(0.5);
  return filter_.reset(xv, P0);
}

template <typename C>
Status Engine<C>::addReferenceFeature(const ReferencePoint<S>& ref, const GreyImageView& image) {
  // SPEC §9: anchored at the initial camera centre, the ray to X_j, rho =
  // 1/|X_j - r_WC|. The feature depends on the camera through the anchor and
  // through d = X_j - r_WC (J_y_a), and on X_j's own uncertainty (J_y_p).
  const Vec3<S> r = filter_.pose().template segment<3>(L::kR);
  Vec6<S> y;
  Mat<S, 6, 3> J_y_p, J_y_a;
  Status st = euclideanToInverseDepth<S>(r, ref.X_W, y, &J_y_p, &J_y_a);
  if (st != Status::kOk) return st;
  Patch patch;
  st = patch.extract(image, roundPx(double(ref.uv(0))), roundPx(double(ref.uv(1))));
  if (st != Status::kOk) return st;
  Mat<S, 6, 13> J_y_xv = Mat<S, 6, 13>::Zero();
  J_y_xv.template block<6, 3>(0, L::kR) = J_y_a;
  const S s2 = params_.sigma_reference_m * params_.sigma_reference_m;
  Mat6<S> P_extra = J_y_p.lazyProduct(J_y_p.transpose()) * s2;
  // The anchor is the camera centre exactly; a small own variance keeps
  // P_extra definite (addFeature's contract) without changing the geometry.
  for (int i = 0; i < 3; ++i) P_extra(L::kAnchor + i, L::kAnchor + i) += s2 * S(1e-2);
  P_extra = (P_extra + P_extra.transpose()).eval() * S(0.5);
  int slot = -1;
  st = filter_.addFeature(y, J_y_xv, P_extra, &slot);
  if (st != Status::kOk) return st;
  FeatureInfo& f = features_[slot];
  f = FeatureInfo{};
  f.id = next_id_++;
  f.patch = patch;
  f.last_matched = frame_index_;
  f.visible = true;
  f.uv = ref.uv;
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
  // Once, so the per-frame test is an integer comparison (no double on an FPU-less core).
  candidate_wait_ns_ = std::int64_t(double(params.candidate_wait_s) * 1e9);
  st = checkFrame(first_frame);
  if (st != Status::kOk) return st;
  st = validator_.configure(params.validation);
  if (st != Status::kOk) return st;
  st = detector_.init(params.detector);
  if (st != Status::kOk) return st;

  PnPParams<S> pnp_params;
  pnp_params.max_rms_px = S(3) * params.sigma_px + S(1);
  PnPResult<S> pnp;
  st = solvePnP<S>(camera_, refs, n, pnp_params, &pnp);
  if (st != Status::kOk) return st;
  st = startFilter(pnp.T_WC);
  if (st != Status::kOk) return st;

  frame_index_ = 0;
  next_id_ = 0;
  candidate_count_ = 0;
  frames_without_match_ = 0;
  detect_start_cell_ = 0;
  for (int j = 0; j < n; ++j) {
    st = addReferenceFeature(refs[j], first_frame.image);
    if (st != Status::kOk) return st;
  }
  last_timestamp_ns_ = first_frame.timestamp_ns;
  prev_pose_ = pnp.T_WC;
  FrameResult<S> scratch;
  detectCandidates(first_frame.image, scratch);
  initialised_ = true;
  return Status::kOk;
}

template <typename C>
void Engine<C>::searchFeatures(const GreyImageView& image, FrameResult<S>& out) {
  // Algorithm 5 for every feature: predict h_i and S_i (Eq. 8–10), search
  // the ellipse. Features whose projection fails or leaves the image are
  // simply not visible this frame (they age).
  ActiveSearchParams<S> asp;
  asp.chi2Gate = params_.chi2_search;
  asp.nSigma = params_.n_sigma;
  asp.maxSearchArea_px = params_.max_search_area_px;
  asp.tauNcc = params_.tau_ncc;
  const S margin = S(Patch::kHalf + 1);
  int m = 0;
  const std::int64_t t0 = now();
  std::int64_t t_search = 0;
  for (int i = 0; i < filter_.featureCount(); ++i) {
    FeatureInfo& f = features_[i];
    f.visible = false;
    Measurement<S>& mi = meas_[m];
    if (filter_.predictMeasurement(i, camera_, mi) != Status::kOk) continue;
    if (!camera_.inImage(mi.h, margin)) continue;
    f.visible = true;
    f.uv = mi.h;
    ++out.predicted;
    mi.sigma_px = Vec2<S>::Constant(params_.sigma_px);
    Mat2<S> S_i = filter_.measurementCovariance(mi);
    // Bounded cost (SPEC §4): an ellipse too large to scan whole is searched
    // coarse-to-fine by activeSearch; only one past its largest stride is
    // not searched this frame.
    const std::int64_t a = now();
    PatchMatch<S> match;
    const Status st = activeSearch<S>(f.patch, image, mi.h, S_i, asp, match);
    t_search += now() - a;
    if (st != Status::kOk || match.outcome == MatchOutcome::kAreaTooLarge) continue;
    ++out.searched;
    if (match.outcome != MatchOutcome::kMatched) continue;
    mi.z = match.z;
    f.uv = match.z;
    ++m;
  }
  out.matched = m;
  out.times.search_us = double(t_search) * 1e-3;
  out.times.measurement_us = microseconds(t0, now()) - out.times.search_us;
}

template <typename C>
void Engine<C>::validateAndUpdate(FrameResult<S>& out) {
  const int m = out.matched;
  if (m == 0) return;
  const std::int64_t t0 = now();
  Status st = filter_.computeInnovation(meas_, m);
  ValidationResult<S> vr;
  if (st == Status::kOk)
    st = validator_.validate(params_.validator, filter_.innovationCovariance(),
                             filter_.innovation(), accepted_, &vr);
  const std::int64_t t1 = now();
  out.times.validation_us = microseconds(t0, t1);
  if (st != Status::kOk) {
    // A bad joint S (or a validator error) skips the update: the frame is
    // prediction only, the filter unchanged (SPEC §6 recovery).
    out.filter_status = st;
    out.matched = 0;
    return;
  }
  out.rejected = vr.r;
  out.validator_evaluated = vr.evaluated;
  out.validator_budget_hit = vr.budgetHit;
  if (sink_) {
    AssociationProblemView<S> view;
    view.frame_index = frame_index_;
    view.m = m;
    view.g = filter_.innovation();
    view.S_joint = filter_.innovationCovariance();
    sink_(sink_context_, view);
  }
  if (vr.r < m) {
    st = filter_.update(accepted_);
    if (st != Status::kOk) out.filter_status = st;
  }
  out.times.update_us = microseconds(t1, now());
  const bool updated = vr.r < m && st == Status::kOk;
  for (int j = 0; j < m; ++j) {
    FeatureInfo& f = features_[meas_[j].feature];
    if (accepted_[j] && updated) {
      f.last_matched = frame_index_;
      f.rejections = 0;
    } else if (!accepted_[j]) {
      ++f.rejections;
    }
  }
}

template <typename C>
void Engine<C>::removeFeatureAt(int slot) {
  if (filter_.removeFeature(slot) != Status::kOk) return;
  // The filter compacts x and P; the metadata follows, keeping slot order.
  for (int i = slot; i < filter_.featureCount(); ++i) features_[i] = features_[i + 1];
}

template <typename C>
void Engine<C>::manageMap(FrameResult<S>& out) {
  // SPEC §8: features not validated for age_max frames, or rejected
  // reject_max frames in a row (moving objects, repeated texture), leave.
  for (int i = filter_.featureCount() - 1; i >= 0; --i) {
    const FeatureInfo& f = features_[i];
    const std::uint32_t age = frame_index_ - f.last_matched;
    if (age > std::uint32_t(params_.age_max) || f.rejections >= params_.reject_max) {
      removeFeatureAt(i);
      ++out.removed;
    }
  }
}

template <typename C>
void Engine<C>::trackAndPromote(const GreyImageView& image, S dt, FrameResult<S>& out) {
  TrackParams tp;
  tp.tauNcc = params_.tau_track;
  Pose<S> now_pose;
  const Mat<S, 7, 1> pose = filter_.pose();
  now_pose.r_WC = pose.template segment<3>(L::kR);
  now_pose.q_WC = pose.template segment<4>(L::kQ);
  // The rotation between the previous and this frame is uncertain by about
  // sigma_w dt; three sigma of it in pixels widen every candidate's window.
  const ConstMatrixView<S> P = filter_.P();
  S var_w = S(0);
  for (int k = 0; k < 3; ++k) var_w = std::fmax(var_w, P(L::kW + k, L::kW + k));
  const S margin = S(params_.track_half_window_px) +
                   S(3) * camera_.intrinsics().fx * std::sqrt(var_w) * dt;
  const int visible = visibleFeatureCount();
  // The map's inverse-depth prior, computed when a promotion first needs it
  // and again after each promotion (the new feature joins the median).
  S rho_prior = S(0);
  bool prior_known = false;
  const std::int64_t t0 = now();
  std::int64_t t_promote = 0;
  int i = 0;
  while (i < candidate_count_) {
    Candidate& c = candidates_[i];
    PatchMatch<S> match;
    CandidateWindow<S> window;
    Status st = predictCandidateWindow<S>(camera_, prev_pose_, c.uv_last, now_pose,
                                          params_.candidate_min_depth_m, margin, window);
    if (st == Status::kOk) {
      tp.halfWindow_px = window.halfWindow_px;
      st = trackPatch<S>(c.patch, image, window.centre, tp, match);
    }
    const bool lost = st != Status::kOk || match.outcome != MatchOutcome::kMatched ||
                      frame_index_ - c.first_frame > std::uint32_t(params_.candidate_max_age);
    if (lost) {
      candidates_[i] = candidates_[--candidate_count_];  // order does not matter
      continue;
    }
    c.uv_last = match.z;
    // SPEC §7: promote once the parallax suffices, or once the candidate has
    // waited while the map is short of features, and a slot is free; capped
    // per frame (max_promotions_per_frame): a candidate over the cap stays a
    // candidate and is looked at again next frame.
    const std::int64_t a = now();
    const bool under_cap =
        params_.max_promotions_per_frame == 0 || out.initialised < params_.max_promotions_per_frame;
    const bool waited = last_timestamp_ns_ - c.first_timestamp_ns >= candidate_wait_ns_ &&
        visible + out.initialised < params_.min_features_on_screen;
    bool promoted = false;
    if (filter_.featureCount() < kMaxFeatures && under_cap && mayPromote(c, now_pose, waited)) {
      if (!prior_known) {
        rho_prior = inverseDepthPrior();
        prior_known = true;
      }
      if (promote(c, now_pose, waited, rho_prior)) {
        ++out.initialised;
        promoted = true;
        prior_known = false;
      }
    }
    t_promote += now() - a;
    if (promoted) {
      candidates_[i] = candidates_[--candidate_count_];
      continue;
    }
    ++i;
  }
  out.times.promotion_us = double(t_promote) * 1e-3;
  out.times.detection_us = microseconds(t0, now()) - out.times.promotion_us;
}

template <typename C>
int Engine<C>::visibleFeatureCount() const {
  int n = 0;
  for (int i = 0; i < filter_.featureCount(); ++i) n += features_[i].visible ? 1 : 0;
  return n;
}

template <typename C>
bool Engine<C>::mayPromote(const Candidate& c, const Pose<S>& now_pose, bool waited) const {
  // Most tracked candidates are far from the parallax test each frame; the
  // parallax alone (no Jacobians) turns those away before promote() builds
  // the whole Promotion. The margins keep every candidate the full test
  // could accept: the two computations round differently, by far less.
  if (waited) return true;
  Parallax<S> px;
  if (computeParallax<S>(camera_, c.pose1, c.uv1, now_pose, c.uv_last, px) != Status::kOk)
    return true;  // let promote() decide on its own triangle
  return px.alpha >= params_.alpha_min - S(1e-3) &&
         px.baseline_m >= params_.b_min * (S(1) - S(1e-3));
}

template <typename C>
typename C::Scalar Engine<C>::inverseDepthPrior() const {
  // The median inverse depth of the visible features (anchor-relative, which
  // is close enough for a prior), 1/depth_prior_m when none is visible.
  S rho[kMaxFeatures];
  int n = 0;
  for (int i = 0; i < filter_.featureCount(); ++i)
    if (features_[i].visible && filter_.feature(i)(L::kRho) > S(0))
      rho[n++] = filter_.feature(i)(L::kRho);
  if (n == 0) return S(1) / params_.depth_prior_m;
  std::nth_element(rho, rho + n / 2, rho + n);
  return rho[n / 2];
}

template <typename C>
bool Engine<C>::promote(const Candidate& c, const Pose<S>& now_pose, bool waited, S rho_prior) {
  // The depth from the parallax (Algorithm 7) when it is measured, fused
  // with the map's inverse-depth prior; the prior alone, on the candidate's
  // ray, when a candidate that waited has no usable triangle.
  Promotion<S> pr;
  Mat6<S> P_extra;
  const Status st = promoteCandidate<S>(camera_, c.pose1, c.uv1, now_pose, c.uv_last, pr);
  const bool measured = st == Status::kOk && pr.y(L::kRho) > S(0);
  const bool parallax = measured && pr.parallax.alpha >= params_.alpha_min &&
                        pr.parallax.baseline_m >= params_.b_min;
  if (!parallax && !waited) return false;
  const S sigma_prior = params_.rho_prior_ratio * rho_prior;
  if (measured) {
    P_extra = promotionInputCovariance<S>(pr.J_y_lambda, c.P_pose1, params_.sigma_px);
    static_cast<void>(
        fuseInverseDepthPrior<S>(filter_.poseCovariance(), rho_prior, sigma_prior, pr, P_extra));
  } else {
    if (promoteOnRay<S>(camera_, c.pose1, c.uv1, rho_prior, pr) != Status::kOk) return false;
    P_extra = promotionInputCovariance<S>(pr.J_y_lambda, c.P_pose1, params_.sigma_px);
    P_extra(L::kRho, L::kRho) += sigma_prior * sigma_prior;
  }
  int slot = -1;
  if (filter_.addFeature(pr.y, pr.J_y_xv, P_extra, &slot) != Status::kOk) return false;
  FeatureInfo& f = features_[slot];
  f = FeatureInfo{};
  f.id = next_id_++;
  f.patch = c.patch;
  f.last_matched = frame_index_;
  f.visible = true;
  f.uv = c.uv_last;
  return true;
}

template <typename C>
void Engine<C>::detectCandidates(const GreyImageView& image, FrameResult<S>& out) {
  // SPEC §7: detect only when visible features + candidates run short, in
  // grid cells holding neither, strongest first, a patch apart.
  const int visible = candidate_count_ + visibleFeatureCount();
  const int room = kMaxCandidates - candidate_count_;
  if (visible >= params_.min_features_on_screen || room <= 0) return;
  const std::int64_t t0 = now();
  const int cols = detector_.gridCols(image.width), rows = detector_.gridRows(image.height);
  const int cells = cols * rows;
  const int cell = detector_.params().cellSize_px;
  for (int k = 0; k < cells; ++k) occupied_[k] = 0;
  int n_avoid = 0;
  auto mark = [&](const Vec2<S>& uv) {
    const int x = roundPx(double(uv(0))), y = roundPx(double(uv(1)));
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    occupied_[(y / cell) * cols + (x / cell)] = 1;
    avoid_[n_avoid++] = PixelCoord{x, y};
  };
  for (int i = 0; i < filter_.featureCount(); ++i)
    if (features_[i].visible) mark(features_[i].uv);
  for (int i = 0; i < candidate_count_; ++i) mark(candidates_[i].uv_last);
  int count = 0;
  if (detector_.detect(image, occupied_, cells, avoid_, n_avoid, detect_start_cell_, corners_,
                       room, count) == Status::kOk) {
    const Mat<S, 7, 1> pose = filter_.pose();
    const Mat<S, 7, 7> P_pose = filter_.poseCovariance();
    for (int k = 0; k < count && candidate_count_ < kMaxCandidates; ++k) {
      Candidate& c = candidates_[candidate_count_];
      if (c.patch.extract(image, corners_[k].x_px, corners_[k].y_px) != Status::kOk) continue;
      c.uv1 = Vec2<S>(S(corners_[k].x_px), S(corners_[k].y_px));
      c.uv_last = c.uv1;
      c.pose1.r_WC = pose.template segment<3>(L::kR);
      c.pose1.q_WC = pose.template segment<4>(L::kQ);
      c.P_pose1 = P_pose;
      c.first_frame = frame_index_;
      c.first_timestamp_ns = last_timestamp_ns_;
      ++candidate_count_;
      ++out.detected;
    }
  }
  // Rotate the first cell scanned so a bounded scan covers the image over frames.
  detect_start_cell_ = (detect_start_cell_ + detector_.params().maxCellsPerCall) % (cells > 0 ? cells : 1);
  out.times.detection_us += microseconds(t0, now());
}

template <typename C>
void Engine<C>::resetTracking() {
  // Keep the pose and its covariance, forget the map and the motion: mapping
  // restarts from DI-D candidates at the last estimate.
  const Mat<S, 7, 1> pose = filter_.pose();
  const Mat<S, 7, 7> P_pose = filter_.poseCovariance();
  CameraState<S> xv = CameraState<S>::Zero();
  xv.template head<7>() = pose;
  CameraCovariance<S> P0 = CameraCovariance<S>::Zero();
  P0.template topLeftCorner<7, 7>() = P_pose;
  for (int i = 0; i < 3; ++i) {
    P0(L::kV + i, L::kV + i) = params_.sigma_v0 * params_.sigma_v0;
    P0(L::kW + i, L::kW + i) = params_.sigma_w0 * params_.sigma_w0;
  }
  // The q block lost its norm direction at renormalisation; restore a tiny one.
  const Quat<S> q = pose.template segment<4>(L::kQ);
  P0.template block<4, 4>(L::kQ, L::kQ) +=
      q.lazyProduct(q.transpose()) * (S(1e-3) * params_.sigma_q0 * params_.sigma_q0);
  if (filter_.reset(xv, P0) != Status::kOk) {
    Pose<S> p;
    p.r_WC = pose.template segment<3>(L::kR);
    p.q_WC = q;
    static_cast<void>(startFilter(p));
  }
  candidate_count_ = 0;
  frames_without_match_ = 0;
}

template <typename C>
void Engine<C>::fillResult(FrameResult<S>& out) const {
  const Mat<S, 7, 1> pose = filter_.pose();
  out.pose.r_WC = pose.template segment<3>(L::kR);
  out.pose.q_WC = pose.template segment<4>(L::kQ);
  out.pose_covariance = filter_.poseCovariance();
  const CameraState<S> xv = filter_.cameraState();
  out.v_W = xv.template segment<3>(L::kV);
  out.w_C = xv.template segment<3>(L::kW);
  out.features = filter_.featureCount();
  out.candidates = candidate_count_;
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
    out.state = TrackingState::kDegraded;
    return out;
  }
  const std::int64_t t_start = now();
  S dt = S(double(frame.timestamp_ns - last_timestamp_ns_) * 1e-9);
  last_timestamp_ns_ = frame.timestamp_ns;
  ++frame_index_;
  if (dt > params_.max_gap_s) {
    // A huge gap: the old velocity says nothing about where the camera is
    // now. Forget it and predict over at most max_gap_s.
    out.time_gap = true;
    static_cast<void>(filter_.resetVelocities(params_.sigma_v0, params_.sigma_w0));
    dt = params_.max_gap_s;
  }

  // Prediction (Eq. 5–7).
  MotionNoise<S> noise;
  noise.sigma_a = params_.sigma_a;
  noise.sigma_alpha = params_.sigma_alpha;
  const Status pst = filter_.predict(dt, noise);
  if (pst != Status::kOk) out.filter_status = pst;
  const std::int64_t t_pred = now();
  out.times.prediction_us = microseconds(t_start, t_pred);

  searchFeatures(frame.image, out);      // Algorithm 5
  validateAndUpdate(out);                // Algorithm 8 (or JCBB, IC, none), Eq. 11–14
  manageMap(out);                        // SPEC §8
  trackAndPromote(frame.image, dt, out); // Algorithm 7
  detectCandidates(frame.image, out);    // SPEC §7

  const int accepted = out.matched - out.rejected;
  if (accepted > 0) {
    frames_without_match_ = 0;
  } else if (filter_.featureCount() > 0) {
    ++frames_without_match_;
  }
  if (frames_without_match_ >= 2 * params_.lost_frames) {
    resetTracking();
    out.state = TrackingState::kReset;
  } else if (frames_without_match_ >= params_.lost_frames) {
    out.state = TrackingState::kLost;
  } else if (accepted == 0 || out.filter_status != Status::kOk || out.time_gap) {
    out.state = TrackingState::kDegraded;
  }
  fillResult(out);
  prev_pose_ = out.pose;
  out.times.total_us = microseconds(t_start, now());
  return out;
}

template class Engine<ConfigF>;
template class Engine<ConfigD>;

}  // namespace didslam
