// Instructions per frame, counted in the emulator (issue 15, item 4).
//
// Under `qemu-system-arm -icount shift=0` the emulated clock advances exactly
// one nanosecond per guest instruction, so any timer clocked from emulated
// time counts instructions. The timer read here is the MPS2 boards' CMSDK APB
// timer 0 (0x40000000 on the AN500 and AN386 alike), which QEMU clocks from
// the board's 25 MHz SYSCLK: one tick per 40 ns, that is per 40 instructions.
// It is 32 bits wide, so a reading wraps only after 2^32 ticks (171 s of
// emulated time, 1.7e11 instructions): every interval of this run is
// unambiguous with a modular subtraction, no wrap interrupt needed.
//
// Without -icount the same timer follows the host's wall clock and the
// "instructions" are not instructions: the calibration line says which case a
// console comes from (its ratio is 1 only under -icount shift=0).
#pragma once

#include <cstdint>

namespace didslam::firmware {

/// The timer's input clock: QEMU's mps2 SYSCLK_FRQ (hw/arm/mps2.c connects
/// every CMSDK timer's pclk to that 25 MHz SYSCLK). calibrationLoopTicks()
/// checks it: a wrong clock shows as a ratio other than 1.
constexpr std::uint32_t kTimerClockHz = 25'000'000u;
/// Emulated nanoseconds per tick, = instructions per tick under -icount
/// shift=0 (1 ns per instruction).
constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000u / kTimerClockHz;
static_assert(kInstructionsPerTick * kTimerClockHz == 1'000'000'000u, "the tick is a whole number of ns");

/// Starts timer 0 counting down freely from 2^32 - 1, interrupt off.
void tickTimerStart();

/// The timer's current count. It counts DOWN: the ticks from `earlier` to
/// `later` are ticksBetween(earlier, later).
std::uint32_t tickTimerNow();

inline std::uint32_t ticksBetween(std::uint32_t earlier, std::uint32_t later) { return earlier - later; }

/// Emulated nanoseconds since tickTimerStart() (= instructions under -icount
/// shift=0), 64-bit and monotonic provided it is called at least once per
/// timer period (171 s). The engine's optional clock (EngineParams::clock_ns),
/// so its per-stage times (FrameResult::times, in us) read as thousands of
/// instructions.
std::int64_t emulatedClockNs();

/// Instructions executed by one iteration of calibrationLoop().
constexpr std::uint32_t kCalibrationLoopInstructions = 4;

/// Runs exactly `iterations` (>= 1) iterations of a 4-instruction loop in
/// inline assembly (kCalibrationLoopInstructions each), so the instructions
/// it executes are known exactly; returns the timer ticks it took, the two
/// timer reads included.
std::uint32_t calibrationLoopTicks(std::uint32_t iterations);

/// Mean, worst and best instructions of a series of timed calls.
struct InstructionStats {
  std::uint32_t count = 0;
  std::uint64_t sum = 0;
  std::uint64_t worst = 0;
  std::uint64_t best = 0;
  std::uint32_t worst_sequence = 0;  ///< the frame (camera sequence) of the worst

  void add(std::uint64_t instructions, std::uint32_t sequence) {
    if (count == 0 || instructions > worst) {
      worst = instructions;
      worst_sequence = sequence;
    }
    if (count == 0 || instructions < best) best = instructions;
    sum += instructions;
    ++count;
  }
  std::uint64_t mean() const { return count > 0 ? sum / count : 0; }
};

}  // namespace didslam::firmware
