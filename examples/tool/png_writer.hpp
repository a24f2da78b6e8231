// A dependency-free PNG encoder for the tool's plots: 8-bit palette images,
// zlib "stored" (uncompressed) deflate blocks, CRC-32 per chunk, Adler-32 over
// the image data (RFC 1950, 1951, 2083). Files are larger than a compressing
// encoder's; every viewer reads them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace didslam::tool {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// An image of palette indices, row-major, width * height bytes.
struct IndexedImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
  std::vector<Rgb> palette;  ///< 1..256 colours; every pixel indexes into it
};

/// CRC-32 (ISO 3309, as in PNG chunks) of n bytes, continuing from crc
/// (0 to start).
std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0);
/// Adler-32 (RFC 1950) of n bytes, continuing from adler (1 to start).
std::uint32_t adler32(const std::uint8_t* data, std::size_t n, std::uint32_t adler = 1);

/// The PNG file's bytes (colour type 3, bit depth 8). Empty when the image
/// is inconsistent (size, palette, or a pixel outside the palette).
std::vector<std::uint8_t> encodePng(const IndexedImage& image);

/// encodePng into a file; false with *error when it cannot be written.
bool writePng(const std::string& path, const IndexedImage& image, std::string* error);

}  // namespace didslam::tool
