// Procedural textures sampled on texel grids with bilinear interpolation:
// seeded value noise, the marker and the checkerboard. Private to the
// synthetic camera; inline because the renderer calls them per pixel.
#pragma once

#include <cmath>
#include <cstdint>

#include <didslam/sim/scene.hpp>

namespace didslam::sim::detail {

/// Integer hash with full avalanche (Wellons' "lowbias32"): lattice values
/// must show no visible structure, or the texture repeats.
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}

/// floor for |x| < 2^31 without a libm call (x86-64's baseline has no
/// rounding instruction, and floorf was a third of the per-pixel cost).
inline std::int32_t floorToInt(float x) {
  const std::int32_t i = static_cast<std::int32_t>(x);  // truncates towards 0
  return static_cast<float>(i) > x ? i - 1 : i;
}

/// Value in [0, 1) of lattice point (i, j) of the texture `key`.
inline float latticeValue(std::uint32_t key, std::int32_t i, std::int32_t j) {
  const std::uint32_t h =
      hash32(key ^ (static_cast<std::uint32_t>(i) * 0x8DA6B343u + static_cast<std::uint32_t>(j) * 0xD8163841u));
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

/// Bilinear interpolation of the lattice at (u, v), in lattice units. The
/// cell's four lattice values come from *cell when it holds this key's cell
/// (i, j), else they are hashed and stored there (cell may be nullptr).
inline float bilinearLattice(std::uint32_t key, float u, float v, LatticeCell* cell) {
  const std::int32_t i = floorToInt(u), j = floorToInt(v);
  const float a = u - static_cast<float>(i), b = v - static_cast<float>(j);
  LatticeCell fresh;
  LatticeCell& c = cell != nullptr ? *cell : fresh;
  if (!c.filled || c.key != key || c.i != i || c.j != j) {
    c.v00 = latticeValue(key, i, j);
    c.v10 = latticeValue(key, i + 1, j);
    c.v01 = latticeValue(key, i, j + 1);
    c.v11 = latticeValue(key, i + 1, j + 1);
    c.key = key;
    c.i = i;
    c.j = j;
    c.filled = true;
  }
  const float top = c.v00 + a * (c.v10 - c.v00);
  const float bottom = c.v01 + a * (c.v11 - c.v01);
  return top + b * (bottom - top);
}

/// Octaves of the value noise: texel sizes (metres) and amplitudes. The
/// coarsest gives blobs a few pixels to tens of pixels across at 1–4 m, the
/// finest the corners that ZNCC patches lock on to.
constexpr int kNoiseOctaves = kTextureOctaves;
constexpr float kNoiseTexel_m[kNoiseOctaves] = {0.24f, 0.10f, 0.045f, 0.02f};
constexpr float kNoiseAmplitude[kNoiseOctaves] = {1.0f, 0.7f, 0.5f, 0.35f};
constexpr float kNoiseInvTexel[kNoiseOctaves] = {1.0f / 0.24f, 1.0f / 0.10f, 1.0f / 0.045f, 1.0f / 0.02f};
constexpr float kNoiseAmplitudeSum = 1.0f + 0.7f + 0.5f + 0.35f;

/// Multi-octave value noise in [0, 1], mean 0.5. An octave whose texel is
/// not at least 1.5 pixel footprints wide fades to its mean (gone at 2/3 of
/// a texel per pixel): without that the far and grazing surfaces alias and
/// shimmer from frame to frame, which makes corners that are not in the scene.
/// cells: kNoiseOctaves lattice cells (or nullptr), see bilinearLattice.
inline float valueNoise(std::uint32_t key, float s_m, float t_m, float footprint_m, LatticeCell* cells) {
  float sum = 0.0f;
  for (int k = 0; k < kNoiseOctaves; ++k) {
    const float inv_texel = kNoiseInvTexel[k];
    float w = 2.0f - 3.0f * footprint_m * inv_texel;
    w = w < 0.0f ? 0.0f : (w > 1.0f ? 1.0f : w);
    float value = 0.5f;
    if (w > 0.0f) {
      // A per-octave key and offset, so the octaves' lattices do not line up.
      const float offset = 0.37f * static_cast<float>(k + 1);
      const float n = bilinearLattice(key + 0x9E3779B9u * static_cast<std::uint32_t>(k + 1),
                                      s_m * inv_texel + offset, t_m * inv_texel + offset,
                                      cells != nullptr ? &cells[k] : nullptr);
      value = 0.5f + w * (n - 0.5f);
    }
    sum += kNoiseAmplitude[k] * value;
  }
  return sum * (1.0f / kNoiseAmplitudeSum);
}

/// Bilinear sampling of a texel function f(i, j) at (u, v) in texel units
/// (texel (i, j) has its centre at (i + 0.5, j + 0.5)).
template <typename F>
inline float bilinearTexels(const F& f, float u, float v) {
  const float x = u - 0.5f, y = v - 0.5f;
  const int i = floorToInt(x), j = floorToInt(y);
  const float a = x - static_cast<float>(i), b = y - static_cast<float>(j);
  const float v00 = f(i, j), v10 = f(i + 1, j), v01 = f(i, j + 1), v11 = f(i + 1, j + 1);
  const float top = v00 + a * (v10 - v00);
  const float bottom = v01 + a * (v11 - v01);
  return top + b * (bottom - top);
}

}  // namespace didslam::sim::detail
