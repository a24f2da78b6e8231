// Grey routes of the V4L2 port. GREY and YUV 4:2:0 are viewed in place (the
// Y plane of I420 is a packed grey image); only YUYV needs a copy, because
// its Y samples are interleaved with chroma.
#include "grey_conversion.hpp"

#include <linux/videodev2.h>

#include <cstddef>

namespace didslam::v4l2 {

int lumaBytesPerPixel(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_GREY:
    case V4L2_PIX_FMT_YUV420: return 1;
    case V4L2_PIX_FMT_YUYV: return 2;
    default: return 0;
  }
}

std::uint32_t greyBytesNeeded(std::uint32_t fourcc, int bytes_per_line, int width, int height) {
  if (width <= 0 || height <= 0 || bytes_per_line <= 0) return 0;
  return std::uint32_t(bytes_per_line) * std::uint32_t(height - 1) +
         std::uint32_t(width) * std::uint32_t(lumaBytesPerPixel(fourcc));
}

void copyYuyvLuma(const std::uint8_t* yuyv, int bytes_per_line, int width, int height, std::uint8_t* grey) {
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = yuyv + std::size_t(y) * std::size_t(bytes_per_line);
    std::uint8_t* dst = grey + std::size_t(y) * std::size_t(width);
    for (int x = 0; x < width; ++x) dst[x] = src[2 * x];
  }
}

}  // namespace didslam::v4l2
