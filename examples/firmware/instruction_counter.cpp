// The tick timer and the calibration loop of instruction_counter.hpp.
#include "instruction_counter.hpp"

namespace didslam::firmware {

namespace {

// CMSDK APB timer registers (Cortex-M System Design Kit TRM, DDI0479, "APB
// timer"): CTRL bit 0 enables, bit 3 enables the interrupt; VALUE counts down
// to 0 and reloads from RELOAD.
struct CmsdkTimer {
  std::uint32_t ctrl;
  std::uint32_t value;
  std::uint32_t reload;
  std::uint32_t intstatus;
};
constexpr std::uintptr_t kTimer0Base = 0x40000000u;
constexpr std::uint32_t kCtrlEnable = 1u << 0;

volatile CmsdkTimer* timer0() { return reinterpret_cast<volatile CmsdkTimer*>(kTimer0Base); }

}  // namespace

void tickTimerStart() {
  volatile CmsdkTimer* const t = timer0();
  t->ctrl = 0;  // stopped, interrupt off, internal clock
  t->reload = 0xFFFFFFFFu;
  t->value = 0xFFFFFFFFu;
  t->ctrl = kCtrlEnable;
}

std::uint32_t tickTimerNow() { return timer0()->value; }

std::int64_t emulatedClockNs() {
  static std::uint32_t last = 0xFFFFFFFFu;  // the count tickTimerStart() set
  static std::uint64_t ticks = 0;
  const std::uint32_t now = tickTimerNow();
  ticks += ticksBetween(last, now);
  last = now;
  return static_cast<std::int64_t>(ticks * kInstructionsPerTick);
}

std::uint32_t calibrationLoopTicks(std::uint32_t iterations) {
  const volatile std::uint32_t* const value = &timer0()->value;
  std::uint32_t t0 = 0, t1 = 0, a = 0, b = 0;
  // Between the two timer loads: the 4 instructions of the loop body per
  // iteration (kCalibrationLoopInstructions), nothing else — the loads are
  // the first and last instruction, so the compiler cannot put code between.
  asm volatile(
      "ldr %[t0], [%[value]]\n"
      "1:\n"
      "adds %[a], %[a], #1\n"
      "eors %[b], %[b], %[a]\n"
      "subs %[n], %[n], #1\n"
      "bne 1b\n"
      "ldr %[t1], [%[value]]\n"
      : [t0] "=&r"(t0), [t1] "=&r"(t1), [a] "+r"(a), [b] "+r"(b), [n] "+r"(iterations)
      : [value] "r"(value)
      : "cc", "memory");
  return ticksBetween(t0, t1);
}

}  // namespace didslam::firmware
