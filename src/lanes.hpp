// Two-lane arithmetic: a pair of scalars added and multiplied lane by lane,
// one SIMD instruction where the target has one (SSE2; NEON, in double on
// AArch64 only), two scalar operations where it has none. For the sums that must vectorise without the
// compiler reassociating them: each lane is its own partial sum, summed in
// the order the code writes, so the result is the same bit for bit with or
// without SIMD. GCC and Clang vector extensions (both compilers the project
// builds with).
#pragma once

#include <cstring>

namespace didslam::lanes {

template <typename S>
struct Lanes2Type;
template <>
struct Lanes2Type<double> {
  typedef double type __attribute__((vector_size(2 * sizeof(double))));
};
template <>
struct Lanes2Type<float> {
  typedef float type __attribute__((vector_size(2 * sizeof(float))));
};

/// Two lanes of S: `+`, `*` lane by lane, `[0]`, `[1]` read a lane.
template <typename S>
using Lanes2 = typename Lanes2Type<S>::type;

/// p[0], p[1], from any alignment.
template <typename S>
inline Lanes2<S> load2(const S* p) {
  Lanes2<S> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

}  // namespace didslam::lanes
