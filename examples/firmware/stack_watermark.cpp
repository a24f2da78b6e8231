// Stack painting and scanning over the linker script's .stack section.
#include "stack_watermark.hpp"

#include <cstdint>

extern "C" {
// From mps2.ld: the stack occupies [__stack_limit, __stack_top).
extern std::uint32_t __stack_limit[];
extern std::uint32_t __stack_top[];
}

namespace didslam::firmware {

namespace {

// A word no ordinary data is likely to be; a stack slot that happens to hold
// it would only make the mark read low by the words above it.
constexpr std::uint32_t kPaint = 0xC0DEF00Du;
// Words left unpainted below the caller's stack pointer: this function's own
// frame (and whatever the compiler turns the loop into) lives there.
constexpr std::uintptr_t kMarginBytes = 128;

}  // namespace

void paintStack() {
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  volatile std::uint32_t* p = __stack_limit;
  // volatile: the loop must stay a loop of word stores, not become a call to
  // memset whose own frame would be painted over.
  const std::uintptr_t end = sp - kMarginBytes;
  while (reinterpret_cast<std::uintptr_t>(p) < end) *p++ = kPaint;
}

std::size_t stackHighWaterBytes() {
  const std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == kPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

std::size_t stackSizeBytes() {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(__stack_limit));
}

}  // namespace didslam::firmware
