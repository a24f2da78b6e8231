// Default assert and log sinks. Weak, so an application (firmware above all)
// replaces them by defining the same functions. The default assert sink
// stops the program with a trap instruction.
#include <didslam/sinks.hpp>

namespace didslam {

__attribute__((weak)) void assertSink(const char* file, int line, const char* condition) {
  static_cast<void>(file);
  static_cast<void>(line);
  static_cast<void>(condition);
  // Not std::abort(): newlib's abort raises a signal whose handler table is
  // heap-allocated (_malloc_r), which the bare-metal poison link rejects.
  __builtin_trap();
}

__attribute__((weak)) void logSink(LogLevel level, const char* message, double value) {
  static_cast<void>(level);
  static_cast<void>(message);
  static_cast<void>(value);
}

}  // namespace didslam
