// Bilinear grey level of an 8-bit image at a sub-pixel point, for the
// marker detectors' edge profiles and code cells (quad_scan.cpp,
// square_marker.cpp, checkerboard_marker.cpp).
#pragma once

#include <didslam/image.hpp>

namespace didslam::detail {

// Bilinear grey level at (x, y); false when the 2x2 neighbourhood leaves the image.
inline bool bilinear(const GreyImageView& image, float x, float y, float* value) {
  // Compared in float first (also refuses NaN): a far point must not reach
  // the int conversion.
  if (!(x >= 0.0f && y >= 0.0f && x < float(image.width - 1) && y < float(image.height - 1))) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - float(x0), ay = y - float(y0);
  const std::uint8_t* r0 = image.row(y0) + x0;
  const std::uint8_t* r1 = r0 + image.stride;
  const float top = float(r0[0]) + ax * (float(r0[1]) - float(r0[0]));
  const float bottom = float(r1[0]) + ax * (float(r1[1]) - float(r1[0]));
  *value = top + ay * (bottom - top);
  return true;
}

}  // namespace didslam::detail
