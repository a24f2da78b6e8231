// The half-resolution ZNCC that ranks the coarse lattice of a large search
// (SPEC §4, coarse-to-fine). Private to the front end.
//
// Why: a P x P ZNCC peak on a corner is about two pixels wide, so a lattice
// of stride 3–8 scored at full resolution often lands where the true
// peak's score has fallen below that of some look-alike nearer a lattice
// point (a dashed tape, a checkerboard), and the true peak is never
// refined. Scored on 2 x 2 block sums the same comparison is a low-pass
// one, whose peak is twice as wide: the lattice point nearest the true
// peak keeps a high score and is among the kept. The block sums are formed
// on the fly at each lattice point: no image pyramid is held.
#pragma once

#include <didslam/patch.hpp>
#include <didslam/zncc.hpp>

#include <cmath>
#include <cstdint>

namespace didslam::frontend::detail {

/// The patch at half resolution: Q x Q sums of 2 x 2 blocks, Q = P / 2, over
/// the patch's first 2Q rows and columns, with the integer statistics of
/// ZNCC over n = Q² values.
class CoarsePatch {
 public:
  static constexpr int kQ = Patch::kSize / 2;
  static constexpr int kN = kQ * kQ;
  // Block sums are at most 4 · 255 and n <= (181 / 2)² (patch.hpp's bound
  // on P): Σ a b and Σ b² are accumulated in 64 bits, n Σ a b and (Σ b)²
  // fit there by far.

  explicit CoarsePatch(const Patch& patch) {
    const std::uint8_t* a = patch.pixels();
    constexpr int P = Patch::kSize;
    std::int64_t s = 0, ss = 0;
    for (int i = 0; i < kQ; ++i)
      for (int j = 0; j < kQ; ++j) {
        const std::uint8_t* p = a + 2 * i * P + 2 * j;
        const std::int32_t v = std::int32_t(p[0]) + p[1] + p[P] + p[P + 1];
        blocks_[i * kQ + j] = v;
        s += v;
        ss += std::int64_t(v) * v;
      }
    sum_ = s;
    const std::int64_t energy = std::int64_t(kN) * ss - s * s;
    inverse_norm_ = energy > 0 ? 1.0f / std::sqrt(float(energy)) : 0.0f;
  }

  /// False when the blocks are flat (every block sum equal): no score.
  bool textured() const { return inverse_norm_ != 0.0f; }

  /// ZNCC of the block sums against those of the image window centred on
  /// (x, y) (the P x P window must fit); kZnccNoScore for a flat window or
  /// patch.
  float score(const GreyImageView& image, int x, int y) const {
    if (inverse_norm_ == 0.0f) return kZnccNoScore;
    const std::uint8_t* top = image.row(y - Patch::kHalf) + (x - Patch::kHalf);
    const int stride = image.stride;
    std::int32_t sb = 0;
    std::int64_t sab = 0, sbb = 0;
    for (int i = 0; i < kQ; ++i) {
      const std::uint8_t* r0 = top + 2 * i * stride;
      const std::uint8_t* r1 = r0 + stride;
      for (int j = 0; j < kQ; ++j) {
        const std::int32_t v = std::int32_t(r0[2 * j]) + r0[2 * j + 1] + r1[2 * j] + r1[2 * j + 1];
        sb += v;
        sbb += std::int64_t(v) * v;
        sab += std::int64_t(blocks_[i * kQ + j]) * v;
      }
    }
    const std::int64_t energyB = std::int64_t(kN) * sbb - std::int64_t(sb) * sb;
    if (energyB <= 0) return kZnccNoScore;
    const std::int64_t num = std::int64_t(kN) * sab - sum_ * sb;
    return float(num) * inverse_norm_ / std::sqrt(float(energyB));
  }

 private:
  std::int32_t blocks_[kN];
  std::int64_t sum_ = 0;
  float inverse_norm_ = 0.0f;
};

}  // namespace didslam::frontend::detail
