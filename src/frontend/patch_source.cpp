// Sampling a feature's neighbourhood and resampling it rotated (patch_source.hpp).
#include <didslam/patch_source.hpp>
#include <didslam/rotation.hpp>

#include <cmath>

namespace didslam {

namespace {

// Bilinear grey level at (x, y) of a row-major grid with `stride` bytes a
// row; the caller keeps (x, y) at least one pixel inside.
float bilinear(const std::uint8_t* p, int stride, float x, float y) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int x0 = int(fx), y0 = int(fy);
  const float ax = x - fx, ay = y - fy;
  const std::uint8_t* r0 = p + y0 * stride + x0;
  const std::uint8_t* r1 = r0 + stride;
  const float top = float(r0[0]) + ax * (float(r0[1]) - float(r0[0]));
  const float bottom = float(r1[0]) + ax * (float(r1[1]) - float(r1[0]));
  return top + ay * (bottom - top);
}

std::uint8_t toGrey(float g) {
  const float r = std::floor(g + 0.5f);
  return std::uint8_t(r < 0.0f ? 0.0f : (r > 255.0f ? 255.0f : r));
}

}  // namespace

Status PatchSource::sample(const GreyImageView& image, float u, float v) {
  valid_ = false;
  if (!image.valid()) return Status::kInvalidArgument;
  if (!std::isfinite(u) || !std::isfinite(v)) return Status::kNonFinite;
  // The whole pixels around the nearest pixel, copied as they are: the
  // sub-pixel offset is applied when a template is resampled, so its pixels
  // are interpolated once (twice would blur a sharp corner below tau_ncc).
  const float xr = std::floor(u + 0.5f), yr = std::floor(v + 0.5f);
  if (!(xr - float(kReach) >= 0.0f) || !(yr - float(kReach) >= 0.0f) ||
      !(xr + float(kReach) <= float(image.width - 1)) ||
      !(yr + float(kReach) <= float(image.height - 1)))
    return Status::kOutsideImage;
  const int x0 = int(xr) - kReach, y0 = int(yr) - kReach;
  for (int r = 0; r < kSide; ++r) {
    const std::uint8_t* src = image.row(y0 + r) + x0;
    for (int c = 0; c < kSide; ++c) pixels_[r * kSide + c] = src[c];
  }
  offset_x_ = u - xr;
  offset_y_ = v - yr;
  valid_ = true;
  return Status::kOk;
}

Status PatchSource::rotated(float angle_rad, Patch& out) const {
  if (!valid_) return Status::kInvalidArgument;
  if (!std::isfinite(angle_rad)) return Status::kNonFinite;
  const float c = std::cos(angle_rad), s = std::sin(angle_rad);
  std::uint8_t pixels[Patch::kPixels];
  for (int r = 0; r < Patch::kSize; ++r)
    for (int col = 0; col < Patch::kSize; ++col) {
      const float dx = float(col - Patch::kHalf), dy = float(r - Patch::kHalf);
      const float x = float(kReach) + offset_x_ + c * dx - s * dy;
      const float y = float(kReach) + offset_y_ + s * dx + c * dy;
      pixels[r * Patch::kSize + col] = toGrey(bilinear(pixels_, kSide, x, y));
    }
  return out.assign(pixels);
}

namespace {

// The image angle of the step from direction d to d + step as camera R_WC
// sees it.
template <typename S>
Status stepAngle(const CameraModel<S>& camera, const Mat3<S>& R_WC, const Vec3<S>& d,
                 const Vec3<S>& step, S& angle) {
  Vec2<S> a, b;
  Status st = camera.project(R_WC.transpose().lazyProduct(d), a, nullptr);
  if (st != Status::kOk) return st;
  st = camera.project(R_WC.transpose().lazyProduct(Vec3<S>(d + step)), b, nullptr);
  if (st != Status::kOk) return st;
  angle = std::atan2(b(1) - a(1), b(0) - a(0));
  return Status::kOk;
}

}  // namespace

template <typename S>
Status imageRoll(const CameraModel<S>& camera, const Quat<S>& q_source, const Quat<S>& q_now,
                 const Vec3<S>& d_W, S& angle_rad) {
  const Mat3<S> R_source = rotationMatrix(q_source), R_now = rotationMatrix(q_now);
  // A step of 1 % of the distance along the source camera's x axis: a few
  // pixels in either image, far above rounding and well inside the lens's
  // local linearity.
  const Vec3<S> step = (S(0.01) * d_W.norm()) * R_source.col(0);
  S a_source, a_now;
  Status st = stepAngle(camera, R_source, d_W, step, a_source);
  if (st != Status::kOk) return st;
  st = stepAngle(camera, R_now, d_W, step, a_now);
  if (st != Status::kOk) return st;
  // Template offsets in the current image map to source offsets turned by
  // a_source - a_now (PatchSource::rotated's angle), wrapped to (-pi, pi].
  S a = a_source - a_now;
  const S pi = S(3.14159265358979323846);
  if (a > pi) a -= S(2) * pi;
  if (a <= -pi) a += S(2) * pi;
  angle_rad = a;
  return Status::kOk;
}

template Status imageRoll<float>(const CameraModel<float>&, const Quat<float>&, const Quat<float>&,
                                 const Vec3<float>&, float&);
template Status imageRoll<double>(const CameraModel<double>&, const Quat<double>&,
                                  const Quat<double>&, const Vec3<double>&, double&);

}  // namespace didslam
