// Patch extraction and its precomputed ZNCC statistics (SPEC §4).
#include <didslam/patch.hpp>

#include <cmath>

namespace didslam {

Status Patch::extract(const GreyImageView& image, int x_px, int y_px) {
  if (!image.valid()) return Status::kInvalidArgument;
  if (!patchFits(image, x_px, y_px)) return Status::kOutsideImage;
  for (int r = 0; r < kSize; ++r) {
    const std::uint8_t* src = image.row(y_px - kHalf + r) + (x_px - kHalf);
    for (int c = 0; c < kSize; ++c) pixels_[r * kSize + c] = src[c];
  }
  computeStatistics();
  return Status::kOk;
}

Status Patch::assign(const std::uint8_t* pixels) {
  if (pixels == nullptr) return Status::kInvalidArgument;
  for (int i = 0; i < kPixels; ++i) pixels_[i] = pixels[i];
  computeStatistics();
  return Status::kOk;
}

void Patch::computeStatistics() {
  // Done once per stored patch so that each of the thousands of evaluations
  // a frame makes needs only the window's sums (zncc_kernel.hpp).
  std::int32_t sum = 0;
  std::int32_t sumSq = 0;
  for (int i = 0; i < kPixels; ++i) {
    const std::int32_t a = pixels_[i];
    sum += a;
    sumSq += a * a;
  }
  sum_ = sum;
  energy_ = std::int64_t(kPixels) * sumSq - std::int64_t(sum) * sum;
  inverse_norm_ = energy_ > 0 ? 1.0f / std::sqrt(float(energy_)) : 0.0f;
  valid_ = true;
}

}  // namespace didslam
