// Assert and log sinks: weak symbols that firmware overrides (STYLE 10).
#pragma once

namespace didslam {

/// Called when an internal invariant is broken (a bug, not bad input).
/// Default: writes nothing and executes a trap instruction. Firmware overrides it (blink an LED,
/// print over a UART); it must not return.
[[noreturn]] void assertSink(const char* file, int line, const char* condition);

enum class LogLevel { kDebug, kInfo, kWarning, kError };

/// Receives the core's diagnostics: a static message and one number. The
/// default drops them (the core does no I/O); hosts and firmware override it.
void logSink(LogLevel level, const char* message, double value);

}  // namespace didslam

/// Checks an invariant in every build type; a failure is a bug.
#define DIDSLAM_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::didslam::assertSink(__FILE__, __LINE__, #cond))
