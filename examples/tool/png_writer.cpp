// PNG encoding without a library (png_writer.hpp).
#include "png_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace didslam::tool {

namespace {

void putBe32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(std::uint8_t(v >> shift));
}

// length, type, data, CRC over type and data.
void putChunk(std::vector<std::uint8_t>* out, const char type[4],
              const std::vector<std::uint8_t>& data) {
  putBe32(out, std::uint32_t(data.size()));
  const std::size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  putBe32(out, crc32(out->data() + type_at, 4 + data.size()));
}

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc) {
  // Bitwise over the reflected polynomial; a plot is a few MB, so no table.
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::uint32_t adler32(const std::uint8_t* data, std::size_t n, std::uint32_t adler) {
  constexpr std::uint32_t kMod = 65521;
  std::uint32_t a = adler & 0xFFFFu, b = adler >> 16;
  for (std::size_t i = 0; i < n; ++i) {
    a = (a + data[i]) % kMod;
    b = (b + a) % kMod;
  }
  return (b << 16) | a;
}

std::vector<std::uint8_t> encodePng(const IndexedImage& image) {
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0 || image.pixels.size() != std::size_t(w) * std::size_t(h) ||
      image.palette.empty() || image.palette.size() > 256)
    return {};
  for (std::uint8_t p : image.pixels)
    if (p >= image.palette.size()) return {};

  // Scanlines: filter type 0 (none), then the row's indices.
  std::vector<std::uint8_t> raw;
  raw.reserve(std::size_t(h) * std::size_t(w + 1));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), image.pixels.begin() + std::ptrdiff_t(y) * w,
               image.pixels.begin() + std::ptrdiff_t(y + 1) * w);
  }
  // zlib stream: CMF/FLG (deflate, 32 KiB window, no dictionary, level 0;
  // 0x7801 is a multiple of 31), stored blocks of at most 65535 bytes, Adler-32.
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t at = 0;
  do {
    const std::size_t len = raw.size() - at < 65535 ? raw.size() - at : 65535;
    const bool last = at + len == raw.size();
    z.push_back(last ? 1 : 0);  // BFINAL, BTYPE 00
    z.push_back(std::uint8_t(len));
    z.push_back(std::uint8_t(len >> 8));
    z.push_back(std::uint8_t(~len));
    z.push_back(std::uint8_t(~len >> 8));
    z.insert(z.end(), raw.begin() + std::ptrdiff_t(at), raw.begin() + std::ptrdiff_t(at + len));
    at += len;
  } while (at < raw.size());
  putBe32(&z, adler32(raw.data(), raw.size()));

  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  putBe32(&ihdr, std::uint32_t(w));
  putBe32(&ihdr, std::uint32_t(h));
  ihdr.insert(ihdr.end(), {8, 3, 0, 0, 0});  // depth 8, palette, deflate, filter 0, no interlace
  putChunk(&png, "IHDR", ihdr);
  std::vector<std::uint8_t> plte;
  for (const Rgb& c : image.palette) plte.insert(plte.end(), {c.r, c.g, c.b});
  putChunk(&png, "PLTE", plte);
  putChunk(&png, "IDAT", z);
  putChunk(&png, "IEND", {});
  return png;
}

bool writePng(const std::string& path, const IndexedImage& image, std::string* error) {
  const std::vector<std::uint8_t> bytes = encodePng(image);
  if (bytes.empty()) {
    *error = path + ": inconsistent image, not written";
    return false;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    *error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) {
    *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace didslam::tool
