// The process noise that adapts to the innovations (beyond SPEC §2, whose
// sigma_a and sigma_alpha are constants): what each update had to change
// in the velocities says how hard the camera was accelerated.
#pragma once

#include <didslam/motion_model.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// The sigma_a, sigma_alpha of each prediction (EngineParams::noise_memory).
/// An update corrects v and w by about the impulses V = a dt, Omega =
/// alpha dt they met since the last one (in a steady filter the velocity
/// correction's covariance approaches the impulses' own, G Q G^T), so
///     sigma_alpha_k^2 ~ |w_post - w_pred|^2 / (3 dt^2)
/// and likewise sigma_a from v. Their exponential mean, `memory` per frame,
/// raises the configured sigmas up to `max_factor` times themselves, never
/// below them. Two scalars of state; no heap.
template <typename S>
class NoiseAdaptation {
 public:
  /// The noise of the next prediction: the configured one, raised.
  MotionNoise<S> noise(const MotionNoise<S>& configured, S max_factor) const;
  /// After a frame's update: the velocities predicted and those after it,
  /// over dt seconds. The engine calls it only for a frame whose update was
  /// applied (one without an update says nothing of the impulses; given
  /// equal velocities this would decay the mean). A non-finite change or a
  /// dt not positive and finite leaves the mean unchanged.
  void observe(const Vec3<S>& v_predicted, const Vec3<S>& w_predicted, const Vec3<S>& v_updated,
               const Vec3<S>& w_updated, S dt, S memory);
  /// Forget what was seen (a new start, a reset, a relocalisation).
  void clear() { var_a_ = var_alpha_ = S(0); }
  S sigmaA() const;      ///< sqrt of the mean, m/s^2 (0 before any update)
  S sigmaAlpha() const;  ///< rad/s^2

 private:
  S var_a_ = S(0), var_alpha_ = S(0);
};

}  // namespace didslam
