// The firmware's assert and log sinks: strong definitions that replace the
// core's weak defaults (include/didslam/sinks.hpp, STYLE 10), writing to the
// semihosting console. A real board would light an LED or write to a UART
// here; the shape is the same.
#include <didslam/sinks.hpp>

#include "console_line.hpp"
#include "semihosting.hpp"

namespace didslam {

void assertSink(const char* file, int line, const char* condition) {
  firmware::ConsoleLine()
      .text("firmware: assertion failed: ")
      .text(condition)
      .text(" at ")
      .text(file)
      .text(":")
      .integer(line)
      .print();
  firmware::exitToHost(firmware::ExitStatus::kAssert);
}

void logSink(LogLevel level, const char* message, double value) {
  const char* name = "debug";
  switch (level) {
    case LogLevel::kDebug: name = "debug"; break;
    case LogLevel::kInfo: name = "info"; break;
    case LogLevel::kWarning: name = "warning"; break;
    case LogLevel::kError: name = "error"; break;
  }
  firmware::ConsoleLine().text("log ").text(name).text(": ").text(message).text(" ").fixed(value, 3).print();
}

}  // namespace didslam
