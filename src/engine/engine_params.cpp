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

}  // namespace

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
         p.min_features_on_screen >= 0 && p.search_budget_windows >= 1 && p.age_max >= 1 && p.reject_max >= 1 && p.lost_frames >= 1;
}

template <typename S>
ActiveSearchParams<S> activeSearchParams(const EngineParams<S>& p) {
  ActiveSearchParams<S> a;
  a.chi2_gate = p.chi2_search;
  a.n_sigma = p.n_sigma;
  a.max_search_area_px = p.max_search_area_px;
  a.tau_ncc = p.tau_ncc;
  return a;
}

template ActiveSearchParams<float> activeSearchParams<float>(const EngineParams<float>&);
template ActiveSearchParams<double> activeSearchParams<double>(const EngineParams<double>&);
template bool paramsValid<float>(const EngineParams<float>&);
template bool paramsValid<double>(const EngineParams<double>&);

}  // namespace didslam
