// Stack high-water mark of the firmware: the stack is painted at reset and
// scanned at the end, so the figure printed is the deepest the stack really
// went over the whole run (rendering, engine, printing), not an estimate.
#pragma once

#include <cstddef>

namespace didslam::firmware {

/// Fills the stack from its limit (the linker's __stack_limit) up to a
/// little below the caller's stack pointer with a fixed pattern. Called once
/// by the reset handler, before anything deeper uses the stack.
void paintStack();

/// Bytes from the top of the stack down to the lowest word that no longer
/// holds the pattern. Equals stackSizeBytes() when the whole stack was used:
/// a stack that overflowed cannot be told from one that was exactly full.
std::size_t stackHighWaterBytes();

/// The stack the linker script reserved (FIRMWARE_STACK_SIZE), bytes.
std::size_t stackSizeBytes();

}  // namespace didslam::firmware
