// The range check of EngineParams (Engine::init() refuses parameters out of
// range with kInvalidArgument).
#include <didslam/candidate_tracker.hpp>
#include <didslam/engine_params.hpp>

#include <cmath>

namespace didslam {

namespace {

template <typename S>
bool positiveFinite(S v) {
  return std::isfinite(v) && v > S(0);
}

template <typename S>
bool relocalisationParamsValid(const RelocalisationParams<S>& r) {
  return positiveFinite(r.max_relative_sigma) && std::isfinite(r.min_zncc) &&
         r.min_zncc >= -1.0f && r.min_zncc <= 1.0f && positiveFinite(r.near_radius_px) &&
         r.ransac_iterations >= 1 && positiveFinite(r.inlier_px) && r.min_inliers >= 5 &&
         r.min_inliers <= kPnPMaxPoints && std::isfinite(r.min_verified_fraction) &&
         r.min_verified_fraction >= S(0) && r.min_verified_fraction <= S(1);
}

}  // namespace

template <typename S>
bool paramsValid(const EngineParams<S>& p) {
  const ActiveSearchParams<S>& search = p.search;
  const TrackParams& track = p.track;
  const S positive[] = {p.sigma_a, p.sigma_alpha, p.sigma_px, p.sigma_r0, p.sigma_q0, p.sigma_v0,
                        p.sigma_w0, p.sigma_reference_m, S(track.min_depth_m), p.candidate_wait_s,
                        p.depth_prior_m, p.rho_prior_ratio, search.chi2_gate, search.n_sigma,
                        search.max_search_area_px, p.alpha_min, p.b_min, p.max_gap_s,
                        p.lost_sigma_px};
  for (S v : positive)
    if (!positiveFinite(v)) return false;
  return std::isfinite(p.promotion_sigma_ratio) && p.promotion_sigma_ratio >= S(0) &&
         std::isfinite(p.promotion_track_px) && p.promotion_track_px >= S(0) &&
         std::isfinite(search.tau_ncc) && search.tau_ncc >= -1.0f && search.tau_ncc <= 1.0f &&
         std::isfinite(track.tau_ncc) && track.tau_ncc >= -1.0f && track.tau_ncc <= 1.0f &&
         track.half_window_px >= 1 && track.half_window_px <= TrackParams::kMaxHalfWindow_px &&
         p.candidate_max_age >= 1 && p.max_promotions_per_frame >= 0 && p.pose_clones >= 0 &&
         p.min_features_on_screen >= 0 && search.budget_windows >= 1 && p.age_max >= 1 &&
         p.reject_max >= 1 && p.lost_frames >= 1 && p.lost_unseen_frames >= 1 &&
         std::isfinite(p.lost_sigma_growth) && p.lost_sigma_growth > S(1) &&
         std::isfinite(p.min_support_fraction) && p.min_support_fraction >= S(0) &&
         p.min_support_fraction <= S(1) && p.min_predicted_for_support >= 1 &&
         std::isfinite(p.noise_memory) && p.noise_memory >= S(0) && p.noise_memory <= S(1) &&
         std::isfinite(p.noise_max_factor) && p.noise_max_factor >= S(1) &&
         std::isfinite(p.widen_match_fraction) && p.widen_match_fraction >= S(0) &&
         p.widen_match_fraction <= S(1) && std::isfinite(p.widen_noise_factor) &&
         p.widen_noise_factor >= S(1) && relocalisationParamsValid(p.relocalisation);
}

template bool paramsValid<float>(const EngineParams<float>&);
template bool paramsValid<double>(const EngineParams<double>&);

}  // namespace didslam
