// Checked ZNCC entry points (SPEC §4); the loop itself is zncc_kernel.hpp.
#include <didslam/zncc.hpp>

#include "frontend/zncc_kernel.hpp"

namespace didslam {

Status zncc(const Patch& patch, const GreyImageView& image, int x_px, int y_px, float& score) {
  score = kZnccNoScore;
  if (!image.valid() || !patch.valid()) return Status::kInvalidArgument;
  if (!patchFits(image, x_px, y_px)) return Status::kOutsideImage;
  score = frontend::detail::znccCentred(patch, image, x_px, y_px);
  return Status::kOk;
}

Status zncc(const Patch& a, const Patch& b, float& score) {
  score = kZnccNoScore;
  if (!a.valid() || !b.valid()) return Status::kInvalidArgument;
  score = frontend::detail::znccAt(a, b.pixels(), Patch::kSize);
  return Status::kOk;
}

}  // namespace didslam
