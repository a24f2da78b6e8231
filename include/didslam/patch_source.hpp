// PatchSource: the neighbourhood a feature's patch is resampled from when the
// camera has rolled since the feature was seen (beyond the SPEC, whose §4
// matches the stored patch as it is; docs/engine.md).
#pragma once

#include <didslam/camera_model.hpp>
#include <didslam/image.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

#include <cstdint>

namespace didslam {

/// The grey pixels within kReach of a feature's nearest pixel, taken once
/// when the feature enters the map, with the feature's sub-pixel offset from
/// that pixel, from which Patch-sized templates rotated by any angle are
/// resampled (bilinear, once; kReach holds every sample: the patch's corner
/// is kHalf sqrt(2) from the centre, plus the half-pixel offset and one for
/// the interpolation). A default source is invalid.
class PatchSource {
 public:
  static constexpr int kReach = Patch::kHalf * 3 / 2 + 2;  ///< >= kHalf sqrt(2) + 3/2
  static constexpr int kSide = 2 * kReach + 1;

  PatchSource() = default;

  /// Copies the kSide x kSide pixels centred on the nearest pixel to (u, v)
  /// and keeps (u, v)'s offset from it. kInvalidArgument for an invalid view,
  /// kNonFinite for a NaN; kOutsideImage unless the whole square lies inside
  /// the image. On failure the source is left invalid.
  Status sample(const GreyImageView& image, float u, float v);

  bool valid() const { return valid_; }

  /// The template of a view rolled by angle_rad since the source was taken:
  /// out(c, r) = source at Rot(angle_rad) (c − kHalf, r − kHalf), rounded to
  /// the nearest grey level. kInvalidArgument for an invalid source,
  /// kNonFinite for a NaN angle.
  Status rotated(float angle_rad, Patch& out) const;

 private:
  std::uint8_t pixels_[kSide * kSide] = {};
  float offset_x_ = 0.0f, offset_y_ = 0.0f;  ///< (u, v) minus the centre pixel, in [-1/2, 1/2]
  bool valid_ = false;
};

/// PatchSource's stand-in in a build without rolled patches
/// (DIDSLAM_ROLLED_PATCHES=OFF): no storage and never valid, so the stored
/// patch is always matched as it is.
class NoPatchSource {
 public:
  Status sample(const GreyImageView&, float, float) { return Status::kInvalidArgument; }
  bool valid() const { return false; }
  Status rotated(float, Patch&) const { return Status::kInvalidArgument; }
};

/// The angle by which the image around a feature has turned between the
/// camera orientation q_source (when its source was taken) and q_now, for
/// PatchSource::rotated: the image direction of the source camera's x axis at
/// the feature, seen from each orientation through the lens, d_W the
/// feature's world direction from the camera (translation over the
/// interval is left out: the neighbourhood's turn is the rotation's). It is
/// the camera's roll at the image centre and follows perspective and
/// distortion off it. kBehindCamera (or the projection's status) when either
/// view cannot see it.
template <typename S>
Status imageRoll(const CameraModel<S>& camera, const Quat<S>& q_source, const Quat<S>& q_now,
                 const Vec3<S>& d_W, S& angle_rad);

}  // namespace didslam
