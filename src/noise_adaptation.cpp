// The process noise from the velocity corrections (noise_adaptation.hpp).
#include <didslam/noise_adaptation.hpp>

#include <cmath>

namespace didslam {

template <typename S>
MotionNoise<S> NoiseAdaptation<S>::noise(const MotionNoise<S>& configured, S max_factor) const {
  MotionNoise<S> n;
  n.sigma_a = std::fmin(std::fmax(configured.sigma_a, sigmaA()), max_factor * configured.sigma_a);
  n.sigma_alpha = std::fmin(std::fmax(configured.sigma_alpha, sigmaAlpha()),
                            max_factor * configured.sigma_alpha);
  return n;
}

template <typename S>
void NoiseAdaptation<S>::observe(const Vec3<S>& v_predicted, const Vec3<S>& w_predicted,
                                 const Vec3<S>& v_updated, const Vec3<S>& w_updated, S dt,
                                 S memory) {
  if (!(dt > S(0)) || !std::isfinite(dt)) return;
  const S per = S(1) / (S(3) * dt * dt);
  const S a2 = (v_updated - v_predicted).squaredNorm() * per;
  const S alpha2 = (w_updated - w_predicted).squaredNorm() * per;
  if (!std::isfinite(a2) || !std::isfinite(alpha2)) return;
  var_a_ = memory * var_a_ + (S(1) - memory) * a2;
  var_alpha_ = memory * var_alpha_ + (S(1) - memory) * alpha2;
}

template <typename S>
S NoiseAdaptation<S>::sigmaA() const {
  return std::sqrt(var_a_);
}

template <typename S>
S NoiseAdaptation<S>::sigmaAlpha() const {
  return std::sqrt(var_alpha_);
}

template class NoiseAdaptation<float>;
template class NoiseAdaptation<double>;

}  // namespace didslam
