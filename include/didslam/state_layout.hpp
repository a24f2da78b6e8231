// StateLayout: the one table of offsets into the EKF state x (SPEC §1, STYLE 8).
#pragma once

namespace didslam {

/// x = [r_WC(3), q_WC(4, w x y z), v_W(3), w_C(3), y_1(6) … y_n(6)],
/// y_i = [x_i, y_i, z_i, theta_i, phi_i, rho_i]. Nothing else in didslam
/// spells these numbers.
struct StateLayout {
  // Camera state x_v.
  static constexpr int kR = 0;   ///< r_WC, camera centre in W, metres
  static constexpr int kQ = 3;   ///< q_WC, Hamilton (w, x, y, z)
  static constexpr int kV = 7;   ///< v_W, linear velocity in W, m/s
  static constexpr int kW = 10;  ///< w_C, angular velocity in C, rad/s
  static constexpr int kCameraDim = 13;
  /// The pose part [r_WC, q_WC] the measurement depends on.
  static constexpr int kPoseDim = 7;

  // Inverse-depth feature y_i, relative to the feature's own offset.
  static constexpr int kAnchor = 0;  ///< a_i = (x_i, y_i, z_i), metres
  static constexpr int kTheta = 3;   ///< azimuth of the ray, rad
  static constexpr int kPhi = 4;     ///< elevation of the ray, rad
  static constexpr int kRho = 5;     ///< inverse depth along the ray, 1/m
  static constexpr int kFeatureDim = 6;

  /// Offset of feature i (0-based) in x.
  static constexpr int feature(int i) { return kCameraDim + kFeatureDim * i; }
  /// Dimension of a state holding n features.
  static constexpr int dim(int n) { return kCameraDim + kFeatureDim * n; }
};

static_assert(StateLayout::kQ == StateLayout::kR + 3, "q follows r");
static_assert(StateLayout::kV == StateLayout::kQ + 4, "v follows q");
static_assert(StateLayout::kW == StateLayout::kV + 3, "w follows v");
static_assert(StateLayout::kCameraDim == StateLayout::kW + 3, "features follow w");
static_assert(StateLayout::kPoseDim == StateLayout::kV, "pose is [r, q]");
static_assert(StateLayout::kFeatureDim == StateLayout::kRho + 1, "rho is last");

}  // namespace didslam
