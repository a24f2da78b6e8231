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
// SMLAD where the DSP extension has it, on a little-endian core (the
// kernel reads a pixel pair as one word, the first pixel the low halfword).
#if defined(__ARM_FEATURE_SIMD32) && !defined(__ARM_BIG_ENDIAN)
#define DIDSLAM_ZNCC_SMLAD 1
#include <arm_acle.h>

#include <cstring>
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

/// The image's share of a score at one window: its Σb and Σb², the same for
/// every patch scored there. A caller that scores many patches at one window
/// (relocalisation's pairing) computes them once and adds crossSum() per
/// patch: znccFromSums() of the three is znccAt() bit for bit.
struct WindowSums {
  std::int32_t sb = 0;
  std::int32_t sbb = 0;
};
inline WindowSums windowSums(const std::uint8_t* topLeft, int stride) {
  constexpr int P = Patch::kSize;
  WindowSums w;
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* b = topLeft + r * stride;
    for (int c = 0; c < P; ++c) {
      const std::int32_t bv = b[c];
      w.sb += bv;
      w.sbb += bv * bv;
    }
  }
  return w;
}
/// Σab of `patch` against the window at topLeft (exact integers: on SSE2
/// the first 8 pixels of each row by PMADDWD, which sums pairs of 16-bit
/// products into 32 bits, then the rest one by one).
inline std::int32_t crossSum(const Patch& patch, const std::uint8_t* topLeft, int stride) {
  constexpr int P = Patch::kSize;
  const std::uint8_t* a = patch.pixels();
  std::int32_t sab = 0;
  int c0 = 0;
#if defined(__SSE2__)
  if constexpr (P >= 8) {  // a row holds the 8 pixels one load reads
    const __m128i zero = _mm_setzero_si128();
    __m128i acc = zero;
    for (int r = 0; r < P; ++r) {
      const __m128i av = _mm_unpacklo_epi8(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a + r * P)), zero);
      const __m128i bv = _mm_unpacklo_epi8(
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(topLeft + r * stride)), zero);
      acc = _mm_add_epi32(acc, _mm_madd_epi16(av, bv));
    }
    acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(1, 0, 3, 2)));
    acc = _mm_add_epi32(acc, _mm_shuffle_epi32(acc, _MM_SHUFFLE(2, 3, 0, 1)));
    sab = _mm_cvtsi128_si32(acc);
    c0 = 8;
  }
#endif
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* b = topLeft + r * stride;
    const std::uint8_t* ar = a + r * P;
    for (int c = c0; c < P; ++c) sab += std::int32_t(ar[c]) * std::int32_t(b[c]);
  }
  return sab;
}
/// Candidates scored together by znccBlockSums().
inline constexpr int kZnccBlock = 8;

/// The window sums of kZnccBlock horizontally consecutive windows, the
/// first with its top-left pixel at `topLeft`: entry k belongs to the
/// window starting k pixels to the right. Reads P + kZnccBlock − 1 bytes of
/// each of P rows, all of which must lie in the image.
///
/// The same exact integer sums as znccAt(), so the same scores bit for bit
/// (a test checks it, and that both kernels below give the same sums).
struct BlockSums {
  std::int32_t sb[kZnccBlock];
  std::int32_t sbb[kZnccBlock];
  std::int32_t sab[kZnccBlock];
};

/// The portable kernel: the three sums of each window, directly. The
/// reference the two fast kernels below are tested against.
inline void znccBlockSumsPortable(const Patch& patch, const std::uint8_t* topLeft, int stride,
                                  BlockSums& out) {
  constexpr int P = Patch::kSize;
  constexpr int N = kZnccBlock;
  const std::uint8_t* a = patch.pixels();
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
}

namespace columns {

inline constexpr int kCols = Patch::kSize + kZnccBlock - 1;  // columns under a block
inline constexpr int kPairs = (Patch::kSize + 1) / 2;  // patch columns (c, c + 1); a_P = 0

// The patch pixels (a_c, a_c+1), c = 2p, of row `ar` packed in one word
// (a_P = 0 past an odd row).
inline std::int32_t pairWeight(const std::uint8_t* ar, int p) {
  const int c = 2 * p;
  const std::uint32_t a0 = ar[c];
  const std::uint32_t a1 = c + 1 < Patch::kSize ? std::uint32_t(ar[c + 1]) : 0u;
  // Halfword 0 of a word is the lower address (little-endian), as SMLAD
  // reads the pair (b_c, b_c+1) below.
  return std::int32_t(a0 | (a1 << 16));
}

// Σab of one patch row, its pair weights w (pairWeight), against one
// widened image row `bw` (kCols + 1 values, the last 0), for the
// kZnccBlock windows. The loops have fixed trip counts and are unrolled
// whole even where the build optimises for size (MinSizeRel, the
// microcontroller configuration): the accumulators then stay in registers,
// which is most of this kernel's speed.
inline void crossRowWeights(const std::int32_t* w, const std::int16_t* bw, std::int32_t* sab) {
#pragma GCC unroll 16
  for (int p = 0; p < kPairs; ++p) {
    const int c = 2 * p;
#if defined(DIDSLAM_ZNCC_SMLAD)
    const int16x2_t wp = w[p];
#pragma GCC unroll 8
    for (int k = 0; k < kZnccBlock; ++k) {
      int16x2_t b;
      std::memcpy(&b, bw + c + k, sizeof b);
      sab[k] = __smlad(b, wp, sab[k]);
    }
#else
    const std::int32_t a0 = w[p] & 0xffff;
    const std::int32_t a1 = w[p] >> 16;
#pragma GCC unroll 8
    for (int k = 0; k < kZnccBlock; ++k) sab[k] += a0 * bw[c + k] + a1 * bw[c + k + 1];
#endif
  }
}

// crossRowWeights with patch row `ar`'s weights formed here.
inline void crossRow(const std::uint8_t* ar, const std::int16_t* bw, std::int32_t* sab) {
  std::int32_t w[kPairs];
#pragma GCC unroll 16
  for (int p = 0; p < kPairs; ++p) w[p] = pairWeight(ar, p);
  crossRowWeights(w, bw, sab);
}

// Image row `row`'s kCols pixels widened into bw.
inline void widenRow(const std::uint8_t* row, std::int16_t* bw) {
#pragma GCC unroll 32
  for (int c = 0; c < kCols; ++c) bw[c] = std::int16_t(row[c]);
}

}  // namespace columns

/// The kernel where SSE2 is not (ARM). As in the SSE2 kernel, Σb and Σb²
/// do not depend on the patch (SPEC §4): the P + kZnccBlock − 1 columns
/// under the block are summed over the P rows once, and each window's two
/// sums then slide along those column sums (add the column entering, drop
/// the one leaving). Only Σab is formed per patch pixel and window, two
/// pixels at a time: with the DSP extension (Cortex-M4/M7, ARMv7-A) one
/// SMLAD adds a_c b_c + a_c+1 b_c+1 to the sum, reading the pair (b_c,
/// b_c+1) as one word of the row widened to 16 bits. Every product and sum
/// is exact in 32 bits (Patch's static_assert), so the sums are those of
/// the portable kernel bit for bit (a test checks it on every target).
inline void znccBlockSumsColumns(const Patch& patch, const std::uint8_t* topLeft, int stride,
                                 BlockSums& out) {
  using namespace columns;
  constexpr int P = Patch::kSize;
  constexpr int N = kZnccBlock;
  static_assert(255 <= 32767, "a widened pixel must fit a signed 16-bit lane");
  const std::uint8_t* a = patch.pixels();
  std::int32_t colB[kCols] = {};
  std::int32_t colBB[kCols] = {};
  std::int32_t sab[N] = {};
  // The widened row and one zero past it, read only against the weight
  // a_P = 0 of an odd patch width.
  std::int16_t bw[kCols + 1];
  bw[kCols] = 0;
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* row = topLeft + r * stride;
    widenRow(row, bw);
#pragma GCC unroll 32
    for (int c = 0; c < kCols; ++c) {
      const std::int32_t bv = bw[c];
      colB[c] += bv;
      colBB[c] += bv * bv;
    }
    crossRow(a + r * P, bw, sab);
  }
  std::int32_t sb = 0;
  std::int32_t sbb = 0;
  for (int c = 0; c < P; ++c) {
    sb += colB[c];
    sbb += colBB[c];
  }
  for (int k = 0; k < N; ++k) {
    if (k > 0) {
      sb += colB[k + P - 1] - colB[k - 1];
      sbb += colBB[k + P - 1] - colBB[k - 1];
    }
    out.sb[k] = sb;
    out.sbb[k] = sbb;
    out.sab[k] = sab[k];
  }
}

#if defined(__SSE2__)
static_assert(kZnccBlock == 8, "the SSE2 kernel scores 8 windows (two sets of 4)");

namespace sse2 {

// 32-bit lane l of v in all four lanes (the shuffle needs an immediate).
inline __m128i broadcastLane(__m128i v, int l) {
  switch (l) {
    case 0: return _mm_shuffle_epi32(v, 0x00);
    case 1: return _mm_shuffle_epi32(v, 0x55);
    case 2: return _mm_shuffle_epi32(v, 0xAA);
    default: return _mm_shuffle_epi32(v, 0xFF);
  }
}

inline __m128i load8(const std::uint8_t* p) {
  return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
}

inline constexpr int kCols = Patch::kSize + kZnccBlock - 1;  // columns under a block
inline constexpr int kChunks = (kCols + 7) / 8;  // of 8 columns; the last ends at kCols
inline constexpr int kPairs = (Patch::kSize + 1) / 2;  // patch columns (c, c + 1) per row
inline constexpr int kRowChunks = (Patch::kSize + 7) / 8;  // of 8 patch columns
// A widened image row: its kCols pixels and one more (read only against a
// zero weight, see crossRow).
inline constexpr int kRowBuffer = kChunks * 8 + 8;

// The last chunk is shifted left to end on the last column, so nothing
// beyond the block's own bytes is read; the overlap is computed twice and
// stored to the same place.
constexpr int chunkStart(int j) { return 8 * j + 8 <= kCols ? 8 * j : kCols - 8; }

// Patch row `ar` widened to 16 bits, 8 columns per vector: 32-bit lane l of
// out[q] is the pair (a_8q+2l, a_8q+2l+1), 0 past the row. The last vector is
// read as the row's last 8 bytes shifted down, so no byte past the row is
// read. A row shorter than 8 has no such chunk: pairWeight() then builds
// each pair from its two bytes instead.
inline void patchRowPairs(const std::uint8_t* ar, __m128i* out) {
  constexpr int P = Patch::kSize;
  if constexpr (P >= 8) {
    const __m128i zero = _mm_setzero_si128();
    for (int q = 0; q + 1 < kRowChunks; ++q)
      out[q] = _mm_unpacklo_epi8(load8(ar + 8 * q), zero);
    out[kRowChunks - 1] =
        _mm_unpacklo_epi8(_mm_srli_si128(load8(ar + P - 8), 8 * kRowChunks - P), zero);
  } else {
    (void)ar;
    (void)out;
  }
}

// The pair (a_c, a_c+1) of patch row `ar` (a_P = 0) in all four lanes.
inline __m128i pairWeight(const std::uint8_t* ar, const __m128i* rowPairs, int p) {
  constexpr int P = Patch::kSize;
  if constexpr (P >= 8) {
    (void)ar;
    return broadcastLane(rowPairs[p / 4], p % 4);
  } else {
    (void)rowPairs;
    const int c = 2 * p;
    return _mm_set1_epi32(int(ar[c]) | (c + 1 < P ? int(ar[c + 1]) << 16 : 0));
  }
}

// Σab of one patch row against one widened image row, for the 8 windows:
// read at 16-bit offset c, lanes (2j, 2j + 1) are the pixels in columns
// c, c + 1 of window 2j; read at c + 1, those of window 2j + 1. One pmaddwd
// per four windows forms a_c b_c + a_c+1 b_c+1 exactly in 32 bits.
// The same with the row's pair weights formed (pairWeight, one per pair).
inline void crossRowWeights(const __m128i* w, const std::int16_t* bw, __m128i& sabEven,
                            __m128i& sabOdd) {
  for (int p = 0; p < kPairs; ++p) {
    const int c = 2 * p;
    sabEven = _mm_add_epi32(
        sabEven, _mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(bw + c)), w[p]));
    sabOdd = _mm_add_epi32(
        sabOdd, _mm_madd_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(bw + c + 1)), w[p]));
  }
}

inline void crossRow(const std::uint8_t* ar, const std::int16_t* bw, __m128i& sabEven,
                     __m128i& sabOdd) {
  __m128i rowPairs[kRowChunks];
  patchRowPairs(ar, rowPairs);
  __m128i w[kPairs];
  for (int p = 0; p < kPairs; ++p) w[p] = pairWeight(ar, rowPairs, p);
  crossRowWeights(w, bw, sabEven, sabOdd);
}

}  // namespace sse2

/// The SSE2 kernel. Σb and Σb² of a window do not depend on the patch
/// (SPEC §4: only Σab does), so they are not accumulated per patch pixel:
/// the kCols columns under the block are summed over the P rows once (Σb in
/// 16 bits, as a column holds at most P·255; Σb² in 32 bits, two rows per
/// pmaddwd) and each window's sums are then P adds of column sums. The
/// rows widened to 16 bits for this are kept (two rows at a time, a few
/// hundred bytes) and Σab is read from them (crossRow). All exact integer
/// arithmetic: the same sums as the portable kernel.
inline void znccBlockSumsSse2(const Patch& patch, const std::uint8_t* topLeft, int stride,
                              BlockSums& out) {
  using namespace sse2;
  constexpr int P = Patch::kSize;
  static_assert(P * 255 <= 65535, "a column sum must fit 16 bits");
  const std::uint8_t* a = patch.pixels();
  const __m128i zero = _mm_setzero_si128();
  __m128i colB[kChunks];
  __m128i colBBLo[kChunks];
  __m128i colBBHi[kChunks];
  for (int j = 0; j < kChunks; ++j) colB[j] = colBBLo[j] = colBBHi[j] = zero;
  __m128i sabEven = zero;
  __m128i sabOdd = zero;
  alignas(16) std::int16_t bw[2][kRowBuffer];
  for (int i = 0; i < kRowBuffer; i += 8) {
    _mm_store_si128(reinterpret_cast<__m128i*>(&bw[0][i]), zero);
    _mm_store_si128(reinterpret_cast<__m128i*>(&bw[1][i]), zero);
  }
  for (int r = 0; r < P; r += 2) {
    const bool pair = r + 1 < P;  // the odd last row is paired with zero
    const std::uint8_t* row0 = topLeft + r * stride;
    const std::uint8_t* row1 = row0 + stride;
    for (int j = 0; j < kChunks; ++j) {
      const int c = chunkStart(j);
      const __m128i x0 = _mm_unpacklo_epi8(load8(row0 + c), zero);
      const __m128i x1 = pair ? _mm_unpacklo_epi8(load8(row1 + c), zero) : zero;
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&bw[0][c]), x0);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&bw[1][c]), x1);
      colB[j] = _mm_add_epi16(colB[j], _mm_add_epi16(x0, x1));
      const __m128i lo = _mm_unpacklo_epi16(x0, x1);  // (b_r, b_r+1) of columns 0..3
      const __m128i hi = _mm_unpackhi_epi16(x0, x1);  // columns 4..7
      colBBLo[j] = _mm_add_epi32(colBBLo[j], _mm_madd_epi16(lo, lo));
      colBBHi[j] = _mm_add_epi32(colBBHi[j], _mm_madd_epi16(hi, hi));
    }
    crossRow(a + r * P, bw[0], sabEven, sabOdd);
    if (pair) crossRow(a + (r + 1) * P, bw[1], sabEven, sabOdd);
  }
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sab), _mm_unpacklo_epi32(sabEven, sabOdd));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sab + 4), _mm_unpackhi_epi32(sabEven, sabOdd));
  // Window k covers columns k .. k + P − 1: P unaligned loads of the column
  // sums give all eight windows at once.
  alignas(16) std::uint16_t cb[kChunks * 8];
  alignas(16) std::int32_t cbb[kChunks * 8];
  for (int j = 0; j < kChunks; ++j) {
    const int c = chunkStart(j);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cb + c), colB[j]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cbb + c), colBBLo[j]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(cbb + c + 4), colBBHi[j]);
  }
  __m128i bbLo = zero;
  __m128i bbHi = zero;
  for (int c = 0; c < P; ++c) {
    bbLo = _mm_add_epi32(bbLo, _mm_loadu_si128(reinterpret_cast<const __m128i*>(cbb + c)));
    bbHi = _mm_add_epi32(bbHi, _mm_loadu_si128(reinterpret_cast<const __m128i*>(cbb + c + 4)));
  }
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sbb), bbLo);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sbb + 4), bbHi);
  if constexpr (Patch::kPixels * 255 <= 65535) {
    // A window's Σb fits 16 bits too (P <= 15): eight windows per add.
    __m128i b = zero;
    for (int c = 0; c < P; ++c)
      b = _mm_add_epi16(b, _mm_loadu_si128(reinterpret_cast<const __m128i*>(cb + c)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sb), _mm_unpacklo_epi16(b, zero));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out.sb + 4), _mm_unpackhi_epi16(b, zero));
  } else {
    for (int k = 0; k < kZnccBlock; ++k) {
      std::int32_t s = 0;
      for (int c = 0; c < P; ++c) s += cb[k + c];
      out.sb[k] = s;
    }
  }
}
#endif

/// The patch's pixel pairs (a_c, a_c+1) of every row as the target's Σab
/// kernel multiplies them, formed once for a whole scan rather than once
/// per block: broadcast into four 16-bit pairs on SSE2 (1 KB), packed into
/// one word elsewhere (264 B).
struct PatchPairs {
  static constexpr int kPairs = (Patch::kSize + 1) / 2;
#if defined(__SSE2__)
  __m128i w[Patch::kSize][kPairs];
#else
  std::int32_t w[Patch::kSize][kPairs];
#endif
  explicit PatchPairs(const Patch& patch) {
    constexpr int P = Patch::kSize;
    for (int r = 0; r < P; ++r) {
      const std::uint8_t* ar = patch.pixels() + r * P;
#if defined(__SSE2__)
      __m128i rowPairs[sse2::kRowChunks];
      sse2::patchRowPairs(ar, rowPairs);
      for (int p = 0; p < kPairs; ++p) w[r][p] = sse2::pairWeight(ar, rowPairs, p);
#else
      for (int p = 0; p < kPairs; ++p) w[r][p] = columns::pairWeight(ar, p);
#endif
    }
  }
};

/// Σab alone of the kZnccBlock windows from `topLeft` — the same rows
/// widened and multiplied as in the target's block kernel
/// (znccBlockSums), so the same sums — for a scan that keeps Σb and Σb² as
/// column sums of its own (region_scan.hpp).
inline void znccBlockCross(const PatchPairs& pairs, const std::uint8_t* topLeft, int stride,
                           std::int32_t* sab) {
  constexpr int P = Patch::kSize;
#if defined(__SSE2__)
  using namespace sse2;
  const __m128i zero = _mm_setzero_si128();
  __m128i sabEven = zero;
  __m128i sabOdd = zero;
  // Zero past the kCols pixels, read only against a zero weight.
  alignas(16) std::int16_t bw[kRowBuffer];
  for (int i = 0; i < kRowBuffer; i += 8) _mm_store_si128(reinterpret_cast<__m128i*>(&bw[i]), zero);
  for (int r = 0; r < P; ++r) {
    const std::uint8_t* row = topLeft + r * stride;
    for (int j = 0; j < kChunks; ++j) {
      const int c = chunkStart(j);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&bw[c]), _mm_unpacklo_epi8(load8(row + c), zero));
    }
    crossRowWeights(pairs.w[r], bw, sabEven, sabOdd);
  }
  _mm_storeu_si128(reinterpret_cast<__m128i*>(sab), _mm_unpacklo_epi32(sabEven, sabOdd));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(sab + 4), _mm_unpackhi_epi32(sabEven, sabOdd));
#else
  using namespace columns;
  for (int k = 0; k < kZnccBlock; ++k) sab[k] = 0;
  std::int16_t bw[kCols + 1];
  bw[kCols] = 0;
  for (int r = 0; r < P; ++r) {
    widenRow(topLeft + r * stride, bw);
    crossRowWeights(pairs.w[r], bw, sab);
  }
#endif
}

/// On SSE2 (every x86-64) the kernel above, about a third of the
/// instructions of the three sums accumulated together per pixel; elsewhere
/// the column-sum kernel.
inline void znccBlockSums(const Patch& patch, const std::uint8_t* topLeft, int stride,
                          BlockSums& out) {
#if defined(__SSE2__)
  znccBlockSumsSse2(patch, topLeft, stride, out);
#else
  znccBlockSumsColumns(patch, topLeft, stride, out);
#endif
}

/// The scores of a block from its sums: znccFromSums() for each window.
/// On SSE2 four windows at a time with the same operations in the same
/// order, so the same floats bit for bit: the integer terms n Σb² − (Σb)²
/// and n Σab − Σa Σb (SPEC §4) are formed in double, where every product
/// and difference is exact (each is at most n² 255² < 2^47 < 2^53), and
/// rounded once to float as the int64 → float conversion rounds them; then
/// the float product, square root and quotient (IEEE, correctly rounded in
/// packed and scalar form alike) and the clamp to [−1, 1]. Windows with
/// n Σb² − (Σb)² <= 0 (flat) get kZnccNoScore as before.
inline void znccBlockScores(const Patch& patch, const BlockSums& sums, float* score) {
#if defined(__SSE2__)
  if (patch.energy() <= 0) {
    for (int k = 0; k < kZnccBlock; ++k) score[k] = kZnccNoScore;
    return;
  }
  const __m128d n = _mm_set1_pd(double(Patch::kPixels));
  const __m128d sumA = _mm_set1_pd(double(patch.sum()));
  const __m128 inverseNorm = _mm_set1_ps(patch.inverseNorm());
  const __m128 zeroF = _mm_setzero_ps();
  const __m128 plusOne = _mm_set1_ps(1.0f);
  const __m128 minusOne = _mm_set1_ps(-1.0f);
  const __m128 noScore = _mm_set1_ps(kZnccNoScore);
  // Two windows of int32 sums -> the two exact terms, rounded to float.
  auto terms = [&](int k, __m128& energyB, __m128& num) {
    const __m128d b =
        _mm_cvtepi32_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(sums.sb + k)));
    const __m128d bb =
        _mm_cvtepi32_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(sums.sbb + k)));
    const __m128d ab =
        _mm_cvtepi32_pd(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(sums.sab + k)));
    energyB = _mm_cvtpd_ps(_mm_sub_pd(_mm_mul_pd(n, bb), _mm_mul_pd(b, b)));
    num = _mm_cvtpd_ps(_mm_sub_pd(_mm_mul_pd(n, ab), _mm_mul_pd(sumA, b)));
  };
  for (int k = 0; k < kZnccBlock; k += 4) {
    __m128 e0, n0, e1, n1;
    terms(k, e0, n0);
    terms(k + 2, e1, n1);
    const __m128 energyB = _mm_movelh_ps(e0, e1);
    const __m128 num = _mm_movelh_ps(n0, n1);
    // An integer rounds to a float > 0 exactly when it is > 0.
    const __m128 textured = _mm_cmpgt_ps(energyB, zeroF);
    __m128 s = _mm_div_ps(_mm_mul_ps(num, inverseNorm), _mm_sqrt_ps(energyB));
    s = _mm_max_ps(_mm_min_ps(s, plusOne), minusOne);
    s = _mm_or_ps(_mm_and_ps(textured, s), _mm_andnot_ps(textured, noScore));
    _mm_storeu_ps(score + k, s);
  }
#else
  for (int k = 0; k < kZnccBlock; ++k)
    score[k] = znccFromSums(patch, sums.sb[k], sums.sbb[k], sums.sab[k]);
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
  float scores[kZnccBlock];
  znccBlockScores(patch, sums, scores);
  for (int x = xs; x <= xe; ++x) out[x - xs] = scores[x - start];
}

/// The best window so far of a scan; strict '>' keeps the first in raster
/// order on ties, so a scan is deterministic.
struct ScanBest {
  float score = kZnccNoScore;
  int x = 0;
  int y = 0;
};

/// ZNCC with the window centred on (x, y); the window must fit.
inline float znccCentred(const Patch& patch, const GreyImageView& image, int x, int y) {
  return znccAt(patch, image.row(y - Patch::kHalf) + (x - Patch::kHalf), image.stride);
}

}  // namespace didslam::frontend::detail
