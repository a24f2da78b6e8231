// Patch: the fixed-size grey patch a feature stores when it is first detected
// and is matched against later (SPEC §4, §7).
#pragma once

#include <didslam/config.hpp>
#include <didslam/image.hpp>
#include <didslam/status.hpp>

#include <cstdint>

namespace didslam {

/// A P x P grey patch, P = the build's odd patch side (Config::kPatchSize,
/// the same for every scalar), centred on an integer pixel, with the integer
/// statistics ZNCC needs precomputed once at extraction:
///   sum()    = Σ a,
///   energy() = n Σ a² − (Σ a)²  (n = P², i.e. n² times the variance).
/// Invariant: when valid(), the statistics match pixels(); a default patch is
/// invalid (no pixels yet) and every matcher rejects it with kInvalidArgument.
/// A flat patch (energy() == 0) is valid but never matches anything.
class Patch {
 public:
  static constexpr int kSize = ConfigF::kPatchSize;  ///< P, pixels (odd)
  static constexpr int kHalf = kSize / 2;            ///< pixels from the centre to an edge
  static constexpr int kPixels = kSize * kSize;      ///< n = P²
  // The per-window sums of ZNCC (Σ b, Σ b², Σ ab over n pixels of at most
  // 255) are accumulated in 32-bit integers: n 255² must fit.
  static_assert(kPixels <= 33025, "patch too large for 32-bit ZNCC sums");

  Patch() = default;

  /// Copies the P x P pixels centred on (x_px, y_px) and computes the
  /// statistics. kInvalidArgument for an invalid view (null data, zero size,
  /// stride < width); kOutsideImage when the patch does not fit, i.e. unless
  /// kHalf <= x_px < width - kHalf and likewise for y. On failure the patch
  /// is unchanged.
  Status extract(const GreyImageView& image, int x_px, int y_px);

  /// Loads P x P row-major pixels (for reference patches held elsewhere).
  /// kInvalidArgument for null.
  Status assign(const std::uint8_t* pixels);

  bool valid() const { return valid_; }
  /// True when the patch has no texture at all (it scores as no match).
  bool flat() const { return energy_ == 0; }
  /// Row-major, pixel (c, r) at pixels()[r * kSize + c].
  const std::uint8_t* pixels() const { return pixels_; }
  std::int32_t sum() const { return sum_; }
  std::int64_t energy() const { return energy_; }
  /// 1 / sqrt(energy()), 0 when flat: saves one square root per evaluation.
  float inverseNorm() const { return inverse_norm_; }

 private:
  void computeStatistics();

  std::uint8_t pixels_[kPixels] = {};
  std::int32_t sum_ = 0;
  std::int64_t energy_ = 0;
  float inverse_norm_ = 0.0f;
  bool valid_ = false;
};

/// True when a patch centred on (x_px, y_px) lies entirely inside the image.
inline bool patchFits(const GreyImageView& image, int x_px, int y_px) {
  return x_px >= Patch::kHalf && y_px >= Patch::kHalf && x_px < image.width - Patch::kHalf &&
         y_px < image.height - Patch::kHalf;
}

}  // namespace didslam
