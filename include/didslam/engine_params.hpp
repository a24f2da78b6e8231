// EngineParams: every runtime parameter of the engine, checked once by
// Engine::init() (SPEC §2, §4, §5, §7–§9).
#pragma once

#include <cstdint>

#include <didslam/active_search.hpp>
#include <didslam/candidate_tracker.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/relocalisation.hpp>
#include <didslam/validation.hpp>

namespace didslam {

/// The runtime parameters of the engine (SPEC §2, §4, §5, §7–§9). Plain
/// values, checked by Engine::init(). Units are SI unless suffixed.
template <typename S>
struct EngineParams {
  // Motion model (SPEC §2). The paper: sigma² = 4 at 15 fps on a smooth
  // hand-held path; real hand-held and drone footage turns harder (chosen
  // over the real sequences: docs/engine.md, "What the defaults do on real
  // footage").
  S sigma_a = S(2);         ///< m/s²
  S sigma_alpha = S(4.5);   ///< rad/s²
  S sigma_px = S(1);      ///< R_uv = diag(sigma_px²), pixels
  /// The process noise that adapts to the innovations (beyond the paper):
  /// after each update the change it made to v and w, squared over 3 dt²,
  /// is the impulse variance that frame implied (an update corrects the
  /// velocities by about the impulse they met); its exponential mean, with
  /// this memory per frame, raises sigma_a and sigma_alpha up to
  /// noise_max_factor times themselves for the next prediction, never
  /// below them. 0 = off. A hand-held turn that starts or stops within two
  /// frames (tum_fr1_rpy: 0.6 to 3 deg a frame) is 5 sigma of sigma_alpha
  /// = 4.5 and leaves the ellipses behind the features; the mean follows it
  /// within a frame or two (the widened search below takes the frame it
  /// starts in). Frames without an accepted update leave the mean as it is.
  /// Needs Config::kFastMotion (DIDSLAM_FAST_MOTION), as the two below do.
  S noise_memory = S(0.7);
  S noise_max_factor = S(3);
  /// A frame whose search matches fewer than widen_match_fraction of the
  /// features predicted in view (at least min_predicted_for_support of
  /// them), or whose validation leaves it unsupported, is searched again
  /// with its prediction widened (beyond the paper): the impulses of
  /// widen_noise_factor times sigma_a and sigma_alpha in all, added to P_vv
  /// (Filter::addMotionNoise), then validated once more. The sudden start
  /// or stop of a turn, which no constant-velocity prior foresees, then
  /// costs one search more instead of the track. 0 = off.
  S widen_match_fraction = S(0.5);
  S widen_noise_factor = S(3);
  // Initial state (SPEC §9): P0 around the PnP pose.
  S sigma_r0 = S(0.01);   ///< m
  S sigma_q0 = S(0.01);   ///< rad per axis
  S sigma_v0 = S(0.05);   ///< m/s (the camera starts at rest)
  S sigma_w0 = S(0.05);   ///< rad/s
  /// Reference points' world positions are known to this, metres; it sets
  /// their features' ray and inverse-depth variance.
  S sigma_reference_m = S(0.002);
  /// Active search (SPEC §4). The engine's defaults: the gate chi2_gate
  /// 5.991 (95 % of chi2(2)), the box n_sigma 3, tau_ncc 0.8, ellipses over
  /// max_search_area_px 900 (not ActiveSearchParams' 1000) searched
  /// coarse-to-fine, and budget_windows 20000 ZNCC windows a frame (at
  /// 752x480 the real sequences use at most 12 400, the median 11 100). The
  /// engine lowers each feature's max_search_area_px to its share of what is
  /// left of budget_windows.
  /// (In field order: chi2_gate, n_sigma, max_search_area_px,
  /// budget_windows, tau_ncc, subpixel. Braces rather than a function
  /// returning them: 700 B less flash on the Cortex-M7.)
  ActiveSearchParams<S> search{S(5.991), S(3), S(900), 20000, 0.8f, true};
  // Validation (SPEC §5). 1-point RANSAC: on real footage it holds where
  // HOHCT and JCBB let a consistent drift through (docs/results.md, "Choosing
  // the default validator": EuRoC 1.7-2.0 % of path against HOHCT's 5.9-10.3
  // % over nine perturbed process noises). HOHCT, the paper's test, is one
  // key away (validator = hohct) and is what the synthetic suites assert.
  ValidationMethod validator = ValidationMethod::kOnePointRansac;
  ValidationOptions validation{};
  // DI-D (SPEC §7).
  S alpha_min = S(0.0873);   ///< rad (paper: 5°)
  /// m: the least baseline of a parallax promotion, a floor against pose
  /// noise only: an absolute length suits one scene, so the parallax
  /// alpha_min is the test.
  S b_min = S(0.01);
  /// With a value above 0, a parallax promotion also needs the measured
  /// inverse depth's sigma within this fraction of it (SPEC §7, beyond the
  /// paper): the test that follows depth, baseline, both poses' uncertainty
  /// and the pixel noise together. 0 = off (the default): 0.05 lowers the
  /// synthetic hand-held medians by about 40 % but costs relocalisation
  /// (docs/results.md, "A depth the parallax measured").
  S promotion_sigma_ratio = S(0);
  /// Pixels: a parallax promotion also needs its track to be one static
  /// point (SPEC §7, beyond the paper). The point the track's first and
  /// current views triangulate must lie this near the ray a middle frame of
  /// the track saw it on (the frame at its last power-of-two age, so between
  /// half the track and its end; the angle times f_x, trackResidual); else
  /// the candidate is dropped. The test runs once the parallax reaches
  /// alpha_min, even below b_min (5° over less than 1 cm is no scene's).
  /// Tracks that slide along a look-alike edge or pattern pass the
  /// parallax test with depths far too near: on a drone's
  /// sweep 6-19 px, where a track on a wall is 0.4 px; 2 of EuRoC's 3
  /// parallax promotions at 19 px (docs/results.md, "A drone's sweep").
  /// 0 = off.
  S promotion_track_px = S(4);
  /// Pose clones at most in the state at once (SPEC §7, beyond the paper;
  /// FeatureMap::addClone): the pose of a frame that detects candidates is
  /// copied into a map slot with its correlations, and the features its
  /// candidates become are anchored to it, so their anchors are correlated
  /// with the camera as they truly are. Without it pose 1's covariance enters
  /// a new feature as noise independent of the camera: each feature then
  /// counts as an independent absolute reference, and a filter that replaces
  /// its map grows sure of a drifting position and scale (docs/results.md,
  /// "A drone's sweep"). A clone takes a map slot while a candidate of its
  /// frame lives; a frame that finds none free (or this many held) detects
  /// its candidates without one, as with 0 (off). Rarely more than two are
  /// held: 2, 4 and 8 run the sweep bit for bit alike.
  int pose_clones = 4;
  /// A candidate tracked this long while the map is short of visible
  /// features is promoted whatever its parallax, its inverse depth fused
  /// with the prior below (SPEC §7; Civera's undelayed start): under
  /// rotation a candidate may never reach alpha_min. With
  /// Config::kFastMotion, so is one tracked 3 frames or more that the image
  /// motion would carry out of view before this wait is over, and a visible
  /// feature counts towards min_features_on_screen only while the motion
  /// keeps it in view this long (CandidateStore).
  S candidate_wait_s = S(0.3);
  /// The inverse-depth prior: the median inverse depth of the map's visible
  /// features (1/depth_prior_m when none), with a standard deviation of
  /// rho_prior_ratio times itself.
  S depth_prior_m = S(2);
  S rho_prior_ratio = S(1);
  /// Candidate tracking (SPEC §7): a candidate is searched over the image
  /// band of its ray from track.min_depth_m (0.25 m) to infinity, seen from
  /// the current pose, widened by track.half_window_px (4) plus three sigma
  /// of the rotation the filter is unsure of between two frames (the
  /// engine sets each call's half_window_px to that window's); track.tau_ncc
  /// (0.85) is the least ZNCC that keeps a candidate.
  /// (In field order: half_window_px, tau_ncc, subpixel, min_depth_m.)
  TrackParams track{4, 0.85f, true, 0.25f};
  int candidate_max_age = 90;      ///< frames a candidate may wait for parallax
  /// Candidates promoted in one frame at most; 0 = no limit (the paper).
  /// Beyond the paper: candidates detected together reach the parallax (or
  /// their wait) together, and a burst of promotions enters the map with
  /// errors correlated through one pose; the rest wait a frame, still tracked.
  int max_promotions_per_frame = 3;
  /// Detect when visible features + candidates fall below this (with
  /// Config::kFastMotion, only the visible features that stay in view for
  /// candidate_wait_s count; candidate_wait_s above)
  int min_features_on_screen = 20;
  CornerDetectorParams detector{};
  // Bounded map (SPEC §8).
  int age_max = 30;                ///< frames since the last validated match
  int reject_max = 3;              ///< consecutive validator rejections
  // Robustness.
  S max_gap_s = S(1);        ///< larger time gaps reset the velocities
  /// Frames without an accepted match before the engine is lost at the
  /// latest: it then keeps its well-estimated features in the relocalisation
  /// map and relocalises (SPEC §8a), or, with relocalisation.enabled false,
  /// resets after twice as many.
  int lost_frames = 15;
  /// With relocalisation, a frame without an accepted match is lost (not
  /// degraded) once the median predicted search sigma
  /// (FrameResult::search_sigma_px) exceeds both lost_sigma_px and
  /// lost_sigma_growth (> 1) times its value in the last frame with
  /// accepted matches: the prediction alone no longer says where the
  /// features are. Tracking runs at 2-5 px at 15-30 fps on a smooth rig (a
  /// black frame adds about 4 px a frame at 15 fps), but at over 20 px at 10
  /// fps on a drone, where pixels alone made every unmatched frame a loss.
  S lost_sigma_px = S(15);
  S lost_sigma_growth = S(2);
  /// With relocalisation, lost after this many frames without an accepted
  /// match in which no feature of the map is predicted in view: the camera
  /// has turned away from everything it mapped, the pose is dead reckoning
  /// and the map's metric scale cannot carry over to what is seen now
  /// (tum_fr1_rpy turns away within a second; carried on, its estimate ran
  /// 0.7 m away while reported ok — docs/results.md, "A map in view").
  int lost_unseen_frames = 3;
  /// When at least min_predicted_for_support features are predicted in view
  /// and the validator accepts fewer than min_support_fraction of them, the
  /// frame does not support the estimate: the few accepted are likelier
  /// look-alikes than the features (a violent shake, a diverged estimate),
  /// so their update is not applied. On the real sequences such frames
  /// occur only after an estimate diverged (docs/results.md).
  S min_support_fraction = S(0.2);
  int min_predicted_for_support = 8;
  RelocalisationParams<S> relocalisation{};
  /// Optional monotonic clock for the per-stage times; null gives zeros (the
  /// core reads no clock of its own).
  std::int64_t (*clock_ns)() = nullptr;
};

/// True when every parameter is in its range (positive and finite sigmas
/// and thresholds, ZNCC thresholds in [-1, 1], counts at least 1).
template <typename S>
bool paramsValid(const EngineParams<S>& p);

}  // namespace didslam
