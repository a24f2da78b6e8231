// The ZNCC inner loop shared by zncc(), active search and candidate tracking.
// Private: callers have already checked the view, the patch and the bounds.
#pragma once

#include <didslam/patch.hpp>
#include <didslam/zncc.hpp>

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace didslam::frontend::detail {

/// The score from the three window sums (shared by both kernels).
inline float znccFromSums(const Patch& patch, std::int32_t sb, std::int32_t sbb, std::int32_t sab) {
  const std::int64_t n = Patch::kPixels;
  const std::int64_t energyB = n * sbb - std::int64_t(sb) * sb;
  if (energyB <= 0 || patch.energy() <= 0) return kZnccNoScore;
  const std::int64_t num = n * sab - std::int64_t(patch.sum()) * sb;
  float score = float(num) * patch.inverseNorm() / std::sqrt(float(energyB));
  // Rounding of the float normalisation may step just past ±1.
  if (score > 1.0f) score = 1.0f;
  if (score < -1.0f) score = -1.0f;
  return score;
}

/// ZNCC of `patch` against the P x P window whose top-left pixel is
/// `topLeft` in an image with row pitch `stride`. The three window sums are
/// exact 32-bit integer sums (Patch's static_assert bounds them); only the
/// final normalisation is floating point, so the score is deterministic and
/// a flat window (zero variance) is detected exactly, never a NaN.
inline float znccAt(const Patch& patch, const std::uint8_t* topLeft, int stride) {
  constexpr int P = Patch::kSize;
  const std::uint8_t* a = patch.pixels();
  std::int32_t sb = 0;
  std::int32_t sbb = 0;
  std::int32_t sab = 0;
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* b = topLeft + r * stride;
    const std::uint8_t* ar = a + r * P;
    // One window at a time: the scalar path, for single scores and the
    // tails of rows (znccBlock() is the fast path).
    for (int c = 0; c < P; ++c) {
      const std::int32_t bv = b[c];
      sb += bv;
      sbb += bv * bv;
      sab += std::int32_t(ar[c]) * bv;
    }
  }
  return znccFromSums(patch, sb, sbb, sab);
}

/// Candidates scored together by znccBlockSums().
inline constexpr int kZnccBlock = 8;

/// The window sums of kZnccBlock horizontally consecutive windows, the
/// first with its top-left pixel at `topLeft`: entry k belongs to the
/// window starting k pixels to the right. Reads P + kZnccBlock − 2 bytes of
/// each of P rows, all of which must lie in the image.
///
/// The same exact integer sums as znccAt(), so the same scores bit for bit
/// (a test checks it). On SSE2 (every x86-64) the eight candidates are
/// scored together: for two patch columns c, c + 1 the image bytes of all
/// eight windows are interleaved as 16-bit pairs (b_c, b_c+1) and one
/// pmaddwd per four windows forms a_c b_c + a_c+1 b_c+1 exactly in 32 bits
/// (and b² and b likewise), about a sixth of the instructions of one
/// window at a time. The compiler does not find this by itself (its
/// auto-vectorised widening loop was slower than scalar). Elsewhere the
/// portable loop below runs; a NEON version is not written yet.
struct BlockSums {
  std::int32_t sb[kZnccBlock];
  std::int32_t sbb[kZnccBlock];
  std::int32_t sab[kZnccBlock];
};

inline void znccBlockSums(const Patch& patch, const std::uint8_t* topLeft, int stride,
                          BlockSums& out) {
  constexpr int P = Patch::kSize;
  const std::uint8_t* a = patch.pixels();
#if defined(__SSE2__)
  static_assert(kZnccBlock == 8, "the SSE2 kernel scores 8 windows (two halves of 4)");
  const __m128i zero = _mm_setzero_si128();
  const __m128i ones = _mm_set1_epi16(1);
  __m128i sbLo = zero, sbHi = zero, sbbLo = zero, sbbHi = zero, sabLo = zero, sabHi = zero;
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* row = topLeft + r * stride;
    const std::uint8_t* ar = a + r * P;
    int c = 0;
    for (; c + 1 < P; c += 2) {
      // Lanes k of x0 / x1: the pixel in column c / c + 1 of window k.
      const __m128i x0 = _mm_unpacklo_epi8(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c)), zero);
      const __m128i x1 = _mm_unpacklo_epi8(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c + 1)), zero);
      const __m128i pLo = _mm_unpacklo_epi16(x0, x1);  // windows 0..3
      const __m128i pHi = _mm_unpackhi_epi16(x0, x1);  // windows 4..7
      const __m128i w = _mm_set1_epi32(int(ar[c]) | (int(ar[c + 1]) << 16));
      sabLo = _mm_add_epi32(sabLo, _mm_madd_epi16(pLo, w));
      sabHi = _mm_add_epi32(sabHi, _mm_madd_epi16(pHi, w));
      sbbLo = _mm_add_epi32(sbbLo, _mm_madd_epi16(pLo, pLo));
      sbbHi = _mm_add_epi32(sbbHi, _mm_madd_epi16(pHi, pHi));
      sbLo = _mm_add_epi32(sbLo, _mm_madd_epi16(pLo, ones));
      sbHi = _mm_add_epi32(sbHi, _mm_madd_epi16(pHi, ones));
    }
    if (c < P) {  // the odd last column, paired with zero
      const __m128i x0 = _mm_unpacklo_epi8(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + c)), zero);
      const __m128i pLo = _mm_unpacklo_epi16(x0, zero);
      const __m128i pHi = _mm_unpackhi_epi16(x0, zero);
      const __m128i w = _mm_set1_epi32(int(ar[c]));
      sabLo = _mm_add_epi32(sabLo, _mm_madd_epi16(pLo, w));
      sabHi = _mm_add_epi32(sabHi, _mm_madd_epi16(pHi, w));
      sbbLo = _mm_add_epi32(sbbLo, _mm_madd_epi16(pLo, pLo));
      sbbHi = _mm_add_epi32(sbbHi, _mm_madd_epi16(pHi, pHi));
      sbLo = _mm_add_epi32(sbLo, _mm_madd_epi16(pLo, ones));
      sbHi = _mm_add_epi32(sbHi, _mm_madd_epi16(pHi, ones));
    }
  }
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sb), sbLo);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sb + 4), sbHi);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sbb), sbbLo);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sbb + 4), sbbHi);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sab), sabLo);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sab + 4), sabHi);
#else
  constexpr int N = kZnccBlock;
  for (int k = 0; k < N; ++k) {
    out.sb[k] = 0;
    out.sbb[k] = 0;
    out.sab[k] = 0;
  }
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* row = topLeft + r * stride;
    for (int c = 0; c < P; ++c) {
      const std::int32_t av = a[r * P + c];
      const std::uint8_t* b = row + c;
      for (int k = 0; k < N; ++k) {
        const std::int32_t bv = b[k];
        out.sb[k] += bv;
        out.sbb[k] += bv * bv;
        out.sab[k] += av * bv;
      }
    }
  }
#endif
}

/// Scores the windows centred on (x, y), x in [xs, xe] (xe − xs <
/// kZnccBlock, every window fits), into out[x − xs] with one block. A run
/// that would read past the last window that fits is computed from a block
/// shifted left and the extra entries ignored; only an image narrower than
/// a block falls back to one window at a time.
inline void scoreRun(const Patch& patch, const GreyImageView& image, int y, int xs, int xe,
                     float* out) {
  const int xMax = image.width - 1 - Patch::kHalf;
  int start = xs;
  if (start + kZnccBlock - 1 > xMax) start = xMax - kZnccBlock + 1;
  if (start < Patch::kHalf) {
    for (int x = xs; x <= xe; ++x)
      out[x - xs] = znccAt(patch, image.row(y - Patch::kHalf) + (x - Patch::kHalf), image.stride);
    return;
  }
  BlockSums sums;
  znccBlockSums(patch, image.row(y - Patch::kHalf) + (start - Patch::kHalf), image.stride, sums);
  for (int x = xs; x <= xe; ++x) {
    const int k = x - start;
    out[x - xs] = znccFromSums(patch, sums.sb[k], sums.sbb[k], sums.sab[k]);
  }
}

/// The best window so far of a scan; strict '>' keeps the first in raster
/// order on ties, so a scan is deterministic.
struct ScanBest {
  float score = kZnccNoScore;
  int x = 0;
  int y = 0;
};

/// Scores the windows centred on (x, y), x in [x0, x1] (every one must fit
/// in the image), in increasing x, into `best`.
inline void scanRow(const Patch& patch, const GreyImageView& image, int y, int x0, int x1,
                    ScanBest& best) {
  for (int x = x0; x <= x1; x += kZnccBlock) {
    const int xe = x + kZnccBlock - 1 < x1 ? x + kZnccBlock - 1 : x1;
    float scores[kZnccBlock];
    scoreRun(patch, image, y, x, xe, scores);
    for (int k = 0; k <= xe - x; ++k) {
      if (scores[k] > best.score) {
        best.score = scores[k];
        best.x = x + k;
        best.y = y;
      }
    }
  }
}

/// ZNCC with the window centred on (x, y); the window must fit.
inline float znccCentred(const Patch& patch, const GreyImageView& image, int x, int y) {
  return znccAt(patch, image.row(y - Patch::kHalf) + (x - Patch::kHalf), image.stride);
}

}  // namespace didslam::frontend::detail
