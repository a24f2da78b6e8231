// CameraModel: pinhole with radial–tangential distortion (SPEC §3).
#pragma once

#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Intrinsics in the OpenCV convention: u = f_x x_d + c_x, v = f_y y_d + c_y,
/// distortion (k1, k2, p1, p2, k3) on normalised coordinates. Pixels; the
/// centre of the top-left pixel is (0, 0).
template <typename S>
struct CameraIntrinsics {
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  S fx = S(0), fy = S(0), cx = S(0), cy = S(0);
  S k1 = S(0), k2 = S(0), p1 = S(0), p2 = S(0), k3 = S(0);
  /// Rolling shutter: seconds from the first row's exposure to the last's,
  /// rows read top to bottom; 0 for a global shutter (rolling_shutter.hpp).
  S readout_s = S(0);
};

/// The same intrinsics in another scalar type (e.g. a double calibration
/// for a float engine).
template <typename To, typename From>
CameraIntrinsics<To> castIntrinsics(const CameraIntrinsics<From>& k) {
  CameraIntrinsics<To> out;
  out.width = k.width;
  out.height = k.height;
  out.fx = To(k.fx);
  out.fy = To(k.fy);
  out.cx = To(k.cx);
  out.cy = To(k.cy);
  out.k1 = To(k.k1);
  out.k2 = To(k.k2);
  out.p1 = To(k.p1);
  out.p2 = To(k.p2);
  out.k3 = To(k.k3);
  out.readout_s = To(k.readout_s);
  return out;
}

/// Invariant after a successful init(): finite parameters, f_x, f_y > 0,
/// positive image size. A default-constructed model is invalid and every
/// call on it returns kInvalidArgument.
template <typename S>
class CameraModel {
 public:
  /// Bounded Newton iterations of unproject().
  static constexpr int kMaxUndistortIterations = 20;

  CameraModel() = default;

  /// kInvalidArgument for a non-positive size or focal length or a readout_s
  /// outside [0, 1] s, kNonFinite for a NaN/Inf parameter; the model is then
  /// left as it was.
  Status init(const CameraIntrinsics<S>& intrinsics);

  bool valid() const { return valid_; }
  const CameraIntrinsics<S>& intrinsics() const { return k_; }

  /// Normalised (x_n, y_n) to distorted (x_d, y_d), with the 2x2 Jacobian.
  Vec2<S> distort(const Vec2<S>& xn, Mat2<S>* J_xd_xn) const;

  /// Camera-frame point (or direction) to pixel, with d(u,v)/d(p_C) when
  /// J_uv_pC is not null. kBehindCamera when p_C.z is not positive;
  /// kOutsideImage beyond foldRadius(), where the distortion polynomial turns
  /// back and would place a point far outside the view inside the image.
  Status project(const Vec3<S>& p_C, Vec2<S>& uv, Mat<S, 2, 3>* J_uv_pC) const;

  /// The normalised radius r = |x_n| at which the radial distortion
  /// r (1 + k1 r² + k2 r⁴ + k3 r⁶) first stops growing (its derivative
  /// 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶ reaches 0), searched up to
  /// kFoldSearchRadius (84°); kFoldSearchRadius when it grows over all of
  /// that range (nothing past 84° off the axis is projected).
  /// Beyond it the polynomial folds back: with k1 = -0.1 alone, a point 72°
  /// off the axis lands where one 9° off it does.
  S foldRadius() const { return fold_radius_; }
  static constexpr double kFoldSearchRadius = 10.0;

  /// Pixel to normalised undistorted coordinates by Newton's method on the
  /// distortion (at most kMaxUndistortIterations steps), with d(x_n)/d(u,v)
  /// when J_xn_uv is not null. kNotConverged when the residual stays above
  /// 1e-3 px (float) / 1e-6 px (double), or the distortion folds over there.
  Status unproject(const Vec2<S>& uv, Vec2<S>& xn, Mat2<S>* J_xn_uv) const;

  /// True when (u, v) lies at least margin_px inside the image.
  bool inImage(const Vec2<S>& uv, S margin_px) const;

 private:
  CameraIntrinsics<S> k_{};
  S fold_radius_ = S(0);
  S fold_radius2_ = S(0);
  bool valid_ = false;
};

extern template class CameraModel<float>;
extern template class CameraModel<double>;

}  // namespace didslam
