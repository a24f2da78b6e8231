// The semihosting console of the firmware: text to the host's standard
// output (here qemu's, through -semihosting-config ... chardev=stdio) and the
// run's exit status back to the host, by direct semihosting calls.
//
// No stdio, no librdimon: newlib's stdio allocates its stream buffers (and
// rdimon's start-up initialises stdio), which the heap stub rejects at link
// time. Lines are formatted by ConsoleLine (console_line.hpp) instead.
#pragma once

#include <cstddef>

namespace didslam::firmware {

/// The exit statuses the firmware reports (qemu exits with the same one).
enum class ExitStatus : int {
  kPass = 0,         ///< the run met every bound
  kBoundMissed = 1,  ///< the run finished but a bound was missed (printed)
  kSetupFailed = 2,  ///< the camera or the engine could not be started
  kAssert = 3,       ///< DIDSLAM_ASSERT failed (a bug)
  kFault = 4,        ///< a CPU fault (HardFault, BusFault, …)
};

/// Opens the host's console (SYS_OPEN of ":tt"). Called once by the reset
/// handler, before main and before any static constructor; until then
/// consoleWrite() writes nothing.
void consoleInit();

/// Writes `n` bytes to the console. Safe from fault handlers.
void consoleWrite(const char* text, std::size_t n);

/// Ends the run: the host (qemu) exits with `status`.
[[noreturn]] void exitToHost(ExitStatus status);

}  // namespace didslam::firmware
