// Grey 8-bit images as non-owning views, and the frame the core is pushed
// (SPEC §10, §12; STYLE 1).
#pragma once

#include <cstdint>

namespace didslam {

/// A read-only view of a grey 8-bit image: pixel (x, y) is
/// data[y * stride + x], x to the right, y down, 0 <= x < width,
/// 0 <= y < height. The view never owns its pixels.
struct GreyImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  int stride = 0;  ///< bytes from one row to the next, >= width

  bool valid() const { return data != nullptr && width > 0 && height > 0 && stride >= width; }
  std::uint8_t at(int x, int y) const { return data[y * stride + x]; }
  const std::uint8_t* row(int y) const { return data + y * stride; }
};

/// A writable view, for code that fills a frame buffer (renderers, ports).
struct MutableGreyImageView {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;

  bool valid() const { return data != nullptr && width > 0 && height > 0 && stride >= width; }
  std::uint8_t& at(int x, int y) const { return data[y * stride + x]; }
  std::uint8_t* row(int y) const { return data + y * stride; }
  GreyImageView view() const { return GreyImageView{data, width, height, stride}; }
};

/// One camera frame: the image and when it was exposed.
struct Frame {
  GreyImageView image;
  std::int64_t timestamp_ns = 0;  ///< monotonic, nanoseconds
  std::uint32_t sequence = 0;     ///< frame counter of the source
};

}  // namespace didslam
