// Helpers shared by the synthetic-camera tests: an independent double
// precision ray from a pixel (through CameraModel, not the renderer's float
// Newton), bilinear image sampling, and static frame buffers.
#pragma once

#include <cmath>
#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/image.hpp>
#include <didslam/pose.hpp>
#include <didslam/rotation.hpp>

namespace didslam::test {

constexpr int kSimWidth = 424;
constexpr int kSimHeight = 240;

/// World direction of the ray through pixel uv (not normalised).
inline bool pixelRay(const CameraModel<double>& model, const Pose<double>& T_WC, const Vec2<double>& uv,
                     Vec3<double>* d_W) {
  Vec2<double> xn;
  if (model.unproject(uv, xn, nullptr) != Status::kOk) return false;
  *d_W = rotationMatrix<double>(T_WC.q_WC) * Vec3<double>(xn(0), xn(1), 1.0);
  return true;
}

/// The point where the ray meets the plane p(axis) = value; false if behind.
inline bool rayPlane(const Pose<double>& T_WC, const Vec3<double>& d_W, int axis, double value,
                     Vec3<double>* p_W) {
  if (d_W(axis) == 0.0) return false;
  const double t = (value - T_WC.r_WC(axis)) / d_W(axis);
  if (!(t > 0.0)) return false;
  *p_W = T_WC.r_WC + t * d_W;
  return true;
}

inline double sampleBilinear(const GreyImageView& img, double u, double v) {
  const int i = int(std::floor(u)), j = int(std::floor(v));
  const double a = u - i, b = v - j;
  const double top = img.at(i, j) * (1 - a) + img.at(i + 1, j) * a;
  const double bottom = img.at(i, j + 1) * (1 - a) + img.at(i + 1, j + 1) * a;
  return top * (1 - b) + bottom * b;
}

inline Vec2<double> projectWorld(const CameraModel<double>& model, const Pose<double>& T_WC,
                                 const Vec3<double>& p_W, bool* ok) {
  Vec2<double> uv(0, 0);
  const Vec3<double> p_C = rotationMatrix<double>(T_WC.q_WC).transpose() * (p_W - T_WC.r_WC);
  *ok = model.project(p_C, uv, nullptr) == Status::kOk;
  return uv;
}

}  // namespace didslam::test
