// SPEC §7: the DI-D candidates' detection, tracking and promotion policy.
#include <didslam/candidate_store.hpp>
#include <didslam/candidate_tracker.hpp>
#include <didslam/delayed_init.hpp>
#include <didslam/detection_cells.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/rolling_shutter.hpp>
#include <didslam/rotation.hpp>
#include <didslam/state_layout.hpp>

#include <cmath>
#include <limits>

namespace didslam {

namespace {

using L = StateLayout;

std::int64_t now(std::int64_t (*clock_ns)()) { return clock_ns ? clock_ns() : 0; }

// Nearest pixel, in the engine's own scalar (no double per frame).
template <typename S>
int roundPx(S v) {
  return int(std::floor(v + S(0.5)));
}

// A candidate tracked this many frames may be promoted before its wait when
// the motion is about to carry it out of view (trackAndPromote): one frame
// more than the first power-of-two age past 1, so it has a third view for
// the track test (promotion_track_px).
constexpr std::uint32_t kLeavingMinAge = 3;

// The image motion of this frame (detection_cells.hpp): the camera's
// velocities in its own frame and the map's median inverse depth, which is
// also the inverse-depth prior of a promotion (SPEC §7).
template <typename C>
DetectionCellsInput<typename C::Scalar> imageMotion(const CameraIntrinsics<typename C::Scalar>& k,
                                                    const Filter<C>& filter,
                                                    const FeatureMap<C>& map,
                                                    typename C::Scalar depth_prior_m) {
  using S = typename C::Scalar;
  DetectionCellsInput<S> in;
  in.intrinsics = &k;
  in.margin_px = S(Patch::kHalf + 1);
  in.t_C = rotationMatrix<S>(filter.pose().q_WC).transpose() * filter.motion().v_W;
  in.w_C = filter.motion().w_C;
  in.rho = map.medianVisibleInverseDepth(filter, S(1) / depth_prior_m);
  return in;
}

}  // namespace

template <typename C>
Status CandidateStore<C>::init(const EngineParams<S>& params) {
  const Status st = detector_.init(params.detector);
  if (st != Status::kOk) return st;
  // Once, so the per-frame test is an integer comparison (no double on an FPU-less core).
  wait_ns_ = std::int64_t(double(params.candidate_wait_s) * 1e9);
  clear();
  return Status::kOk;
}

template <typename C>
void CandidateStore<C>::clear() {
  count_ = 0;
  detect_start_cell_ = 0;
}

template <typename C>
void CandidateStore<C>::trackAndPromote(const GreyImageView& image, const FrameContext& ctx,
                                        Filter<C>& filter, FeatureMap<C>& map,
                                        FrameResult<S>& out) {
  const EngineParams<S>& params = *ctx.params;
  TrackParams tp = params.track;  // its half_window_px is set per candidate below
  const Pose<S> now_pose = filter.pose();
  // Under a rolling shutter a candidate is seen from the pose at its own row
  // (rolling_shutter.hpp); the velocities after this frame's update stand in
  // for the previous frame's too. With a global shutter these are the poses.
  const CameraIntrinsics<S>& intrinsics = ctx.camera->intrinsics();
  const CameraMotion<S> motion = filter.motion();
  // The rotation between the previous and this frame is uncertain by about
  // sigma_w dt; three sigma of it in pixels widen every candidate's window.
  const ConstSymmetricView<S> P = filter.P();
  S var_w = S(0);
  for (int k = 0; k < 3; ++k) var_w = std::fmax(var_w, P(L::kW + k, L::kW + k));
  const S margin = S(params.track.half_window_px) +
                   S(3) * ctx.camera->intrinsics().fx * std::sqrt(var_w) * ctx.dt;
  const int visible = map.visibleCount(filter.featureCount());
  // The map's inverse-depth prior, computed when a promotion first needs it
  // and again after each promotion (the new feature joins the median); the
  // image motion that says which candidates are about to leave the view
  // computes it first.
  S rho_prior = S(0);
  bool prior_known = false;
  DetectionCellsInput<S> motion_now;
  if constexpr (Config::kFastMotion) {
    motion_now = imageMotion(intrinsics, filter, map, params.depth_prior_m);
    rho_prior = motion_now.rho;
    prior_known = true;
  }
  const std::int64_t t0 = now(params.clock_ns);
  std::int64_t t_promote = 0;
  int i = 0;
  while (i < count_) {
    Candidate& c = candidates_[i];
    PatchMatch<S> match;
    CandidateWindow<S> window;
    const S row = c.uv_last(1);
    Status st = predictCandidateWindow<S>(
        *ctx.camera, poseAtRow<S>(intrinsics, ctx.prev_pose, motion, row, nullptr), c.uv_last,
        poseAtRow<S>(intrinsics, now_pose, motion, row, nullptr), S(params.track.min_depth_m), margin, window);
    if (st == Status::kOk) {
      tp.half_window_px = window.half_window_px;
      st = trackPatch<S>(c.patch, image, window.centre, tp, match);
    }
    const bool lost = st != Status::kOk || match.outcome != MatchOutcome::kMatched ||
                      ctx.frame - c.first_frame > std::uint32_t(params.candidate_max_age);
    if (lost) {
      candidates_[i] = candidates_[--count_];  // order does not matter
      continue;
    }
    c.uv_last = match.z;
    Mat4<S> J_seen_q;
    const Pose<S> seen_pose = poseAtRow<S>(intrinsics, now_pose, motion, c.uv_last(1), &J_seen_q);
    // Promote once the parallax suffices, or once the candidate has waited
    // while the map is short of features, and a slot is free; capped per
    // frame (max_promotions_per_frame): a candidate over the cap stays a
    // candidate and is looked at again next frame. A candidate the motion
    // field carries out of view before its wait is over has waited (beyond
    // the paper): under a fast turn (tum_fr1_rpy, 70-150 deg/s) candidates
    // cross the image in fewer frames than candidate_wait_s holds, and the
    // map starves while they wait.
    const std::int64_t a = now(params.clock_ns);
    const bool under_cap =
        params.max_promotions_per_frame == 0 || out.initialised < params.max_promotions_per_frame;
    const std::int64_t waited_ns = ctx.timestamp_ns - c.first_timestamp_ns;
    bool waited = waited_ns >= wait_ns_;
    if constexpr (Config::kFastMotion) {
      if (!waited && ctx.frame - c.first_frame >= kLeavingMinAge) {
        const S left_s = S(1e-9) * S(wait_ns_ - waited_ns);
        waited = dwellAt(motion_now, c.uv_last, left_s) < left_s;
      }
    }
    waited = waited && visible + out.initialised < params.min_features_on_screen;
    Outcome outcome = Outcome::kWaits;
    if (filter.featureCount() < kMaxFeatures && under_cap && ctx.may_promote) {
      // Pose 1 as the filter knows it now, for the pre-test and the promotion.
      const PoseOrigin origin = poseOrigin(c, filter, map);
      if (mayPromote(c, origin, ctx, seen_pose, waited)) {
        if (!prior_known) {
          rho_prior = map.medianVisibleInverseDepth(filter, S(1) / params.depth_prior_m);
          prior_known = true;
        }
        outcome = promote(c, origin, image, ctx, seen_pose, J_seen_q, waited, rho_prior, filter, map);
        if (outcome == Outcome::kPromoted) {
          ++out.initialised;
          prior_known = false;
        }
      }
    }
    t_promote += now(params.clock_ns) - a;
    if (outcome != Outcome::kWaits) {  // promoted, or a track of no single point
      candidates_[i] = candidates_[--count_];
      continue;
    }
    // The third view: kept at each power-of-two age, so at a promotion it
    // lies between half the track and its end.
    const std::uint32_t age = ctx.frame - c.first_frame;
    Vec3<S> d_mid;
    S theta, phi;
    if ((age & (age - 1)) == 0 && worldRay<S>(*ctx.camera, seen_pose, c.uv_last, d_mid) == Status::kOk &&
        rayAngles<S>(d_mid, theta, phi, nullptr) == Status::kOk) {
      for (int k = 0; k < 3; ++k) c.mid_centre[k] = seen_pose.r_WC(k);
      c.mid_theta = theta;
      c.mid_phi = phi;
    }
    ++i;
  }
  removeOrphanClones(filter, map);
  out.times.promotion_us = stageMicroseconds(0, t_promote);
  out.times.detection_us = stageMicroseconds(t0, now(params.clock_ns)) - out.times.promotion_us;
}

template <typename C>
void CandidateStore<C>::removeOrphanClones(Filter<C>& filter, FeatureMap<C>& map) const {
  for (int slot = filter.featureCount() - 1; slot >= 0; --slot) {
    if (!map[slot].clone) continue;
    bool used = false;
    for (int i = 0; i < count_ && !used; ++i)
      used = candidates_[i].first_frame == map[slot].last_matched;  // the clone's frame
    if (!used) static_cast<void>(map.removeAt(filter, slot));
  }
}

template <typename C>
bool CandidateStore<C>::mayPromote(const Candidate& c, const PoseOrigin& origin,
                                   const FrameContext& ctx, const Pose<S>& now_pose,
                                   bool waited) const {
  // Most tracked candidates are far from the parallax test each frame; the
  // parallax alone (no Jacobians) turns those away before promote() builds
  // the whole Promotion. The margins keep every candidate the full test
  // could accept: the two computations round differently, by far less.
  if (waited) return true;
  Parallax<S> px;
  if (computeParallax<S>(*ctx.camera, origin.pose1, c.uv1, now_pose, c.uv_last, px) != Status::kOk)
    return true;  // let promote() decide on its own triangle
  return px.alpha >= ctx.params->alpha_min - S(1e-3) &&
         px.baseline_m >= ctx.params->b_min * (S(1) - S(1e-3));
}

template <typename C>
typename CandidateStore<C>::Outcome CandidateStore<C>::promote(
    const Candidate& c, const PoseOrigin& origin, const GreyImageView& image,
    const FrameContext& ctx, const Pose<S>& now_pose, const Mat4<S>& J_now_q, bool waited,
    S rho_prior, Filter<C>& filter, FeatureMap<C>& map) const {
  // The depth from the parallax (Algorithm 7) when it is measured, fused
  // with the map's inverse-depth prior; the prior alone, on the candidate's
  // ray, when a candidate that waited has no usable triangle.
  const EngineParams<S>& params = *ctx.params;
  // Pose 1 (origin) is as the filter knows it now: corrected by its clone's
  // errors when the candidate's frame has one, as it was detected otherwise.
  Promotion<S> pr;
  Mat6<S> P_extra;
  Status st = promoteCandidate<S>(*ctx.camera, origin.pose1, c.uv1, now_pose, c.uv_last, pr);
  // now_pose is the pose at the candidate's row: chain its d q / d q_WC into
  // the q columns (the identity under a global shutter, so skipped there).
  if (st == Status::kOk && ctx.camera->intrinsics().readout_s != S(0)) {
    const Mat<S, 6, 4> J_y_qrow = pr.J_y_xv.template block<6, 4>(0, L::kQ);
    pr.J_y_xv.template block<6, 4>(0, L::kQ) = J_y_qrow.lazyProduct(J_now_q);
  }
  const bool measured = st == Status::kOk && pr.y(L::kRho) > S(0);
  // A parallax the track's third view does not confirm is a slide, not a
  // depth (promotion_track_px): the candidate goes, whether or not it waited.
  // (The third view is always of an earlier frame: it is kept after this.)
  if (measured && params.promotion_track_px > S(0) && pr.parallax.alpha >= params.alpha_min &&
      std::isfinite(c.mid_theta)) {
    const Vec3<S> c_mid(c.mid_centre[0], c.mid_centre[1], c.mid_centre[2]);
    const Vec3<S> d_mid = rayDirection<S>(c.mid_theta, c.mid_phi, nullptr, nullptr);
    S px = S(0);
    if (trackResidual<S>(*ctx.camera, pr.y, c_mid, d_mid, px) != Status::kOk ||
        !(px <= params.promotion_track_px))
      return Outcome::kDropped;
  }
  // The parallax promotes at alpha_min and b_min (SPEC §7) and, with
  // promotion_sigma_ratio set (beyond the paper), when the inverse depth's
  // own sigma — from both poses' covariances and the pixel noise — is within
  // that fraction of it (below): an angle alone passes a triangle whose poses
  // the filter is unsure of (the first frames, a fast turn), and a first
  // passage over alpha_min favours the noise that enlarged alpha.
  bool parallax = measured && pr.parallax.alpha >= params.alpha_min &&
                  pr.parallax.baseline_m >= params.b_min;
  if (!parallax && !waited) return Outcome::kWaits;
  const S sigma_prior = params.rho_prior_ratio * rho_prior;
  if (measured) {
    P_extra = inputCovariance(c, origin, pr, params.sigma_px);
    const S var_measured = measuredVariance(origin, pr, filter, P_extra);
    if (parallax && params.promotion_sigma_ratio > S(0)) {
      const S limit = params.promotion_sigma_ratio * pr.y(L::kRho);
      parallax = var_measured <= limit * limit;
      if (!parallax && !waited) return Outcome::kWaits;
    }
    static_cast<void>(fuseInverseDepthPrior<S>(var_measured, rho_prior, sigma_prior, pr, P_extra));
  } else {
    if (promoteOnRay<S>(*ctx.camera, origin.pose1, c.uv1, rho_prior, pr) != Status::kOk)
      return Outcome::kWaits;
    P_extra = inputCovariance(c, origin, pr, params.sigma_px);
    P_extra(L::kRho, L::kRho) += sigma_prior * sigma_prior;
  }
  return map.add(filter, pr.y, pr.J_y_xv, origin.clone, cloneJacobian(origin, pr), P_extra,
                 c.patch, image, now_pose.q_WC, c.uv_last, ctx.frame) == Status::kOk
             ? Outcome::kPromoted
             : Outcome::kWaits;
}

template <typename C>
typename CandidateStore<C>::PoseOrigin CandidateStore<C>::poseOrigin(
    const Candidate& c, const Filter<C>& filter, const FeatureMap<C>& map) {
  PoseOrigin o;
  o.pose1 = c.pose1;
  o.clone = map.cloneOf(c.first_frame, filter.featureCount());
  if (o.clone >= 0) o.pose1 = clonedPose<S>(c.pose1, filter.feature(o.clone), &o.J_q1_dtheta);
  return o;
}

template <typename C>
Mat6<typename C::Scalar> CandidateStore<C>::cloneJacobian(const PoseOrigin& o,
                                                          const Promotion<S>& pr) {
  return o.clone >= 0 ? promotionCloneJacobian<S>(pr, o.J_q1_dtheta) : Mat6<S>::Zero();
}

template <typename C>
Mat6<typename C::Scalar> CandidateStore<C>::inputCovariance(const Candidate& c,
                                                            const PoseOrigin& o,
                                                            const Promotion<S>& pr, S sigma_px) {
  // Pose 1's covariance is an input of its own only without a clone (SPEC
  // §7); with one it is in the state and the pixels are the only inputs left.
  // The anchor is then the clone's copy exactly; kCloneFloor keeps the new
  // block definite (Filter::addFeature).
  Mat<S, 7, 7> P_pose1 = Mat<S, 7, 7>::Zero();
  if (o.clone < 0) {
    for (int col = 0; col < 7; ++col)
      for (int r = col; r < 7; ++r)
        P_pose1(r, col) = P_pose1(col, r) = c.P_pose1[packedColumnBase(col, 7) + r];
  }
  Mat6<S> P = promotionInputCovariance<S>(pr.J_y_lambda, P_pose1, sigma_px);
  if (o.clone >= 0)
    for (int k = 0; k < 3; ++k) P(L::kAnchor + k, L::kAnchor + k) += kCloneFloor * kCloneFloor;
  return P;
}

template <typename C>
typename C::Scalar CandidateStore<C>::measuredVariance(const PoseOrigin& o,
                                                       const Promotion<S>& pr,
                                                       const Filter<C>& filter,
                                                       const Mat6<S>& P_extra) {
  // sigma_D² of the measured inverse depth: its row of [dy/d pose, dy/d clone]
  // through the joint covariance of the current pose and the clone, plus the
  // inputs' share (measuredInverseDepthVariance without a clone).
  if (o.clone < 0)
    return measuredInverseDepthVariance<S>(filter.poseCovariance(), pr, P_extra);
  constexpr int kU = L::kPoseDim + L::kFeatureDim;
  int rows[kU];
  for (int k = 0; k < L::kPoseDim; ++k) rows[k] = k;
  for (int k = 0; k < L::kFeatureDim; ++k) rows[L::kPoseDim + k] = L::feature(o.clone) + k;
  const ConstSymmetricView<S> P = filter.P();
  Mat<S, 1, kU> J;
  J.template leftCols<L::kPoseDim>() = pr.J_y_xv.template block<1, L::kPoseDim>(L::kRho, 0);
  J.template rightCols<L::kFeatureDim>() = cloneJacobian(o, pr).row(L::kRho);
  S var = P_extra(L::kRho, L::kRho);
  for (int a = 0; a < kU; ++a)
    for (int b = 0; b < kU; ++b) var += J(a) * P(rows[a], rows[b]) * J(b);
  return var;
}

template <typename C>
void CandidateStore<C>::detect(const GreyImageView& image, const FrameContext& ctx,
                               Filter<C>& filter, FeatureMap<C>& map,
                               FrameResult<S>& out) {
  // Detect only when visible features + candidates run short, in grid cells
  // holding neither, strongest first, a patch apart. A visible feature
  // counts only when the motion keeps it in view for candidate_wait_s, the
  // wait of a candidate detected now (beyond the paper): one about to leave
  // cannot stand for the corners that must replace it (on tum_fr1_rpy the
  // camera tilts up while its 18 features crowd the bottom edge, and with
  // them counted nothing was detected until they had gone). Candidates all
  // count: counting their leaving ones too detected every frame on the
  // synthetic sweep, whose pose-clone consistency then failed.
  const int n = filter.featureCount();
  const int room = kMaxCandidates - count_;
  if (room <= 0) return;
  if constexpr (!Config::kFastMotion) {  // the paper's count, before any work
    if (count_ + map.visibleCount(n) >= ctx.params->min_features_on_screen) return;
  }
  const std::int64_t t0 = now(ctx.params->clock_ns);
  DetectionCellsInput<S> in;
  if constexpr (Config::kFastMotion) {
    in = imageMotion(ctx.camera->intrinsics(), filter, map, ctx.params->depth_prior_m);
    const S horizon = ctx.params->candidate_wait_s;
    int lasting = count_;
    for (int i = 0; i < n; ++i)
      if (map[i].visible && dwellAt(in, map[i].uv, horizon) >= horizon) ++lasting;
    if (lasting >= ctx.params->min_features_on_screen) {
      out.times.detection_us += stageMicroseconds(t0, now(ctx.params->clock_ns));
      return;
    }
  }
  const int cols = detector_.gridCols(image.width), rows = detector_.gridRows(image.height);
  const int cells = cols * rows;
  const int cell = detector_.params().cell_size_px;
  // The filter keeps nothing in its P H^T scratch between its update and the
  // next frame's innovation, so detection, which runs there, can use it:
  // the detector's workspace, then (when they fit) this call's arrays.
  void* const scratch = kDetectsInFilterScratch ? filter.borrowScratch() : nullptr;
  void* const workspace = kDetectsInFilterScratch ? scratch : static_cast<void*>(own_workspace_);
  unsigned char* const bytes = static_cast<unsigned char*>(scratch);
  Corner* const corners = kDetectArraysInFilterScratch
                              ? reinterpret_cast<Corner*>(bytes + kCornersOffset)
                              : own_corners_;
  PixelCoord* const avoid = kDetectArraysInFilterScratch
                                ? reinterpret_cast<PixelCoord*>(bytes + kAvoidOffset)
                                : own_avoid_;
  std::uint8_t* const occupied =
      kDetectArraysInFilterScratch ? bytes + kOccupiedOffset : own_occupied_;
  for (int k = 0; k < cells; ++k) occupied[k] = 0;
  int n_avoid = 0;
  auto mark = [&](const Vec2<S>& uv) {
    const int x = roundPx(uv(0)), y = roundPx(uv(1));
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    occupied[(y / cell) * cols + (x / cell)] = 1;
    avoid[n_avoid++] = PixelCoord{x, y};
  };
  for (int i = 0; i < n; ++i)
    if (map[i].visible) mark(map[i].uv);
  for (int i = 0; i < count_; ++i) mark(candidates_[i].uv_last);
  // Of the empty cells, those the motion keeps in view longest are scanned:
  // a corner where the scene enters lives to reach its parallax (or its
  // wait), one where it leaves does not.
  if constexpr (Config::kFastMotion) {  // on an error the cells stay as marked: the raster order
    in.cell_px = cell;
    in.cols = cols;
    in.rows = rows;
    static_cast<void>(selectDetectionCells(in, detector_.params().max_cells_per_call,
                                           detect_start_cell_, occupied));
  }
  int found = 0;
  if (detector_.detect(image, occupied, cells, avoid, n_avoid, detect_start_cell_, corners,
                       room, found, workspace) == Status::kOk) {
    const Pose<S> pose = filter.pose();
    const CameraMotion<S> motion = filter.motion();
    const Mat<S, 7, 7> P_pose = filter.poseCovariance();
    const int count_before = count_;
    for (int k = 0; k < found && count_ < kMaxCandidates; ++k) {
      Candidate& c = candidates_[count_];
      if (c.patch.extract(image, corners[k].x_px, corners[k].y_px) != Status::kOk) continue;
      c.uv1 = Vec2<S>(S(corners[k].x_px), S(corners[k].y_px));
      c.uv_last = c.uv1;
      c.pose1 = poseAtRow<S>(ctx.camera->intrinsics(), pose, motion, c.uv1(1), nullptr);
      for (int col = 0; col < 7; ++col)
        for (int r = col; r < 7; ++r) c.P_pose1[packedColumnBase(col, 7) + r] = P_pose(r, col);
      c.first_frame = ctx.frame;
      c.first_timestamp_ns = ctx.timestamp_ns;
      c.mid_theta = std::numeric_limits<S>::quiet_NaN();  // no third view yet
      ++count_;
      ++out.detected;
    }
    // The frame's pose clone (pose_clones), when it gave candidates: they
    // find it by their first_frame.
    const int n_slots = filter.featureCount();
    if (count_ > count_before && map.cloneCount(n_slots) < ctx.params->pose_clones &&
        n_slots < kMaxFeatures && map.cloneOf(ctx.frame, n_slots) < 0) {
      const Mat6<S> floor = Mat6<S>::Identity() * (kCloneFloor * kCloneFloor);
      static_cast<void>(map.addClone(filter, poseCloneJacobian<S>(pose), floor, ctx.frame));
    }
  }
  // Rotate the first cell scanned so a bounded scan covers the image over frames.
  detect_start_cell_ =
      (detect_start_cell_ + detector_.params().max_cells_per_call) % (cells > 0 ? cells : 1);
  out.times.detection_us += stageMicroseconds(t0, now(ctx.params->clock_ns));
}

template class CandidateStore<ConfigF>;
template class CandidateStore<ConfigD>;

}  // namespace didslam
