// Procedural test images for the front-end tests: seeded value noise, shifted
// copies (bilinear), rendered squares. Written into static buffers; no files.
#pragma once

#include <didslam/image.hpp>

#include <cmath>
#include <cstdint>

namespace didslam::test {

/// A grey image in a fixed buffer (static storage in each test).
struct TestImage {
  static constexpr int kMaxWidth = 320;
  static constexpr int kMaxHeight = 240;
  std::uint8_t data[kMaxWidth * kMaxHeight] = {};
  int width = 0;
  int height = 0;

  void resize(int w, int h) {
    width = w;
    height = h;
  }
  GreyImageView view() const { return GreyImageView{data, width, height, kMaxWidth}; }
  std::uint8_t& at(int x, int y) { return data[y * kMaxWidth + x]; }
  std::uint8_t at(int x, int y) const { return data[y * kMaxWidth + x]; }
  void fill(std::uint8_t v) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) at(x, y) = v;
  }
};

inline std::uint32_t hash3(std::int32_t x, std::int32_t y, std::uint32_t seed) {
  std::uint32_t h = seed * 0x9E3779B1u ^ std::uint32_t(x) * 0x85EBCA77u ^ std::uint32_t(y) * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

/// Lattice value in [0, 1).
inline double latticeValue(int x, int y, std::uint32_t seed) {
  return double(hash3(x, y, seed) >> 8) / double(1u << 24);
}

/// Smooth value noise (smoothstep interpolation of a random lattice of
/// spacing `cell`), continuous in (x, y), in [0, 1].
inline double valueNoise(double x, double y, double cell, std::uint32_t seed) {
  const double u = x / cell;
  const double v = y / cell;
  const double fu = std::floor(u);
  const double fv = std::floor(v);
  const int iu = int(fu);
  const int iv = int(fv);
  double tu = u - fu;
  double tv = v - fv;
  tu = tu * tu * (3.0 - 2.0 * tu);
  tv = tv * tv * (3.0 - 2.0 * tv);
  const double a = latticeValue(iu, iv, seed);
  const double b = latticeValue(iu + 1, iv, seed);
  const double c = latticeValue(iu, iv + 1, seed);
  const double d = latticeValue(iu + 1, iv + 1, seed);
  return (a * (1 - tu) + b * tu) * (1 - tv) + (c * (1 - tu) + d * tu) * tv;
}

/// Two octaves of value noise (cells of 4 and 9 pixels), grey in [20, 235].
inline double texture(double x, double y, std::uint32_t seed) {
  const double n = 0.6 * valueNoise(x, y, 4.0, seed) + 0.4 * valueNoise(x, y, 9.0, seed + 101u);
  return 20.0 + 215.0 * n;
}

inline std::uint8_t toGrey(double v) {
  if (v < 0.0) v = 0.0;
  if (v > 255.0) v = 255.0;
  return std::uint8_t(std::lround(v));
}

/// image(x, y) = texture(x − shiftX, y − shiftY): the texture moved by
/// (shiftX, shiftY) pixels.
inline void renderTexture(TestImage& img, int w, int h, std::uint32_t seed, double shiftX = 0.0,
                          double shiftY = 0.0) {
  img.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = toGrey(texture(x - shiftX, y - shiftY, seed));
}

/// Per-pixel white noise (independent pixels).
inline void renderWhiteNoise(TestImage& img, int w, int h, std::uint32_t seed) {
  img.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at(x, y) = std::uint8_t(hash3(x, y, seed) >> 24);
}

/// dst(x, y) = src(x − shiftX, y − shiftY) by bilinear interpolation of the
/// source pixels (clamped at the edges).
inline void shiftBilinear(const TestImage& src, TestImage& dst, double shiftX, double shiftY) {
  dst.resize(src.width, src.height);
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      const double sx = x - shiftX;
      const double sy = y - shiftY;
      int x0 = int(std::floor(sx));
      int y0 = int(std::floor(sy));
      const double tx = sx - x0;
      const double ty = sy - y0;
      auto px = [&](int xx, int yy) {
        xx = xx < 0 ? 0 : (xx >= src.width ? src.width - 1 : xx);
        yy = yy < 0 ? 0 : (yy >= src.height ? src.height - 1 : yy);
        return double(src.at(xx, yy));
      };
      const double v = (px(x0, y0) * (1 - tx) + px(x0 + 1, y0) * tx) * (1 - ty) +
                       (px(x0, y0 + 1) * (1 - tx) + px(x0 + 1, y0 + 1) * tx) * ty;
      dst.at(x, y) = toGrey(v);
    }
  }
}

/// Fills [x0, x0 + side) x [y0, y0 + side) with v (clipped to the image).
inline void drawSquare(TestImage& img, int x0, int y0, int side, std::uint8_t v) {
  for (int y = y0; y < y0 + side; ++y)
    for (int x = x0; x < x0 + side; ++x)
      if (x >= 0 && y >= 0 && x < img.width && y < img.height) img.at(x, y) = v;
}

}  // namespace didslam::test
