// Default assert and log sinks. Weak, so an application (firmware above all)
// replaces them by defining the same functions.
#include <didslam/sinks.hpp>

#include <cstdlib>

namespace didslam {

__attribute__((weak)) void assertSink(const char* file, int line, const char* condition) {
  static_cast<void>(file);
  static_cast<void>(line);
  static_cast<void>(condition);
  std::abort();
}

__attribute__((weak)) void logSink(LogLevel level, const char* message, double value) {
  static_cast<void>(level);
  static_cast<void>(message);
  static_cast<void>(value);
}

}  // namespace didslam
