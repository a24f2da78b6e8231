// Constant-velocity camera motion model (SPEC §2, Eq. 5–7, Algorithm 3).
#pragma once

#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

template <typename S> using CameraState = Mat<S, 13, 1>;  ///< x_v = [r_WC, q_WC, v_W, w_C]
template <typename S> using CameraCovariance = Mat<S, 13, 13>;

/// Standard deviations of the unknown accelerations: a ~ N(0, sigma_a² I3),
/// alpha ~ N(0, sigma_alpha² I3). The paper used sigma² = 4 at 15 fps.
template <typename S>
struct MotionNoise {
  S sigma_a = S(2);      ///< m/s²
  S sigma_alpha = S(2);  ///< rad/s²
};

/// x_v' = f_v(x_v, V, Omega) over dt with zero impulses (Eq. 5), and when
/// asked F_v = df_v/dx_v (13x13) and G_v = df_v/d(V, Omega) (13x6).
/// The output quaternion is not renormalised here (the filter does it).
/// Precondition: dt finite and positive.
template <typename S>
CameraState<S> predictCameraState(const CameraState<S>& xv, S dt, Mat<S, 13, 13>* F_v,
                                  Mat<S, 13, 6>* G_v);

/// Q = Cov(V, Omega) = diag(sigma_a² dt² I3, sigma_alpha² dt² I3), since
/// V = a dt and Omega = alpha dt (SPEC §2).
template <typename S>
Mat6<S> impulseCovariance(const MotionNoise<S>& noise, S dt);

}  // namespace didslam
