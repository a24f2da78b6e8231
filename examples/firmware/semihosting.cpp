// The console and the exit over the Arm semihosting interface, called
// directly (bkpt 0xAB on M-profile) rather than through newlib's librdimon:
// rdimon's initialise_monitor_handles() calls newlib's __sinit, which brings
// stdio and its malloc'd stream buffers, and the heap stub rejects that link.
#include "semihosting.hpp"

#include <cstdint>

namespace didslam::firmware {

namespace {

// Operation numbers of the Arm semihosting specification (v2.0).
constexpr std::uintptr_t kSysOpen = 0x01;
constexpr std::uintptr_t kSysWrite = 0x05;
constexpr std::uintptr_t kSysExit = 0x18;
constexpr std::uintptr_t kSysExitExtended = 0x20;
constexpr std::uintptr_t kAdpStoppedApplicationExit = 0x20026;
// SYS_OPEN's mode 4 is fopen's "w"; the special name ":tt" is the console.
constexpr std::uintptr_t kOpenModeWrite = 4;

// One semihosting call: operation in r0, pointer to its parameter block in
// r1, result in r0. "memory": the host reads and writes the block.
std::intptr_t call(std::uintptr_t operation, const void* block) {
  register std::uintptr_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = block;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return static_cast<std::intptr_t>(r0);
}

std::intptr_t g_console = -1;

}  // namespace

void consoleInit() {
  static const char kName[] = ":tt";
  const std::uintptr_t block[3] = {reinterpret_cast<std::uintptr_t>(kName), kOpenModeWrite, sizeof kName - 1};
  g_console = call(kSysOpen, block);
}

void consoleWrite(const char* text, std::size_t n) {
  // -1: consoleInit() did not run or the host refused; there is nowhere else
  // to report it. A short write (the result is the bytes NOT written) is the
  // host's problem likewise.
  if (g_console < 0) return;
  const std::uintptr_t block[3] = {static_cast<std::uintptr_t>(g_console), reinterpret_cast<std::uintptr_t>(text), n};
  static_cast<void>(call(kSysWrite, block));
}

void exitToHost(ExitStatus status) {
  // SYS_EXIT_EXTENDED carries the status to the host (qemu exits with it);
  // plain SYS_EXIT on 32-bit Arm can only say "success" or not, so it is the
  // fallback for a host without the extension. A host that returns from
  // both leaves the core waiting here.
  const std::uintptr_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uintptr_t>(status)};
  static_cast<void>(call(kSysExitExtended, block));
  static_cast<void>(call(kSysExit, reinterpret_cast<const void*>(
                                       status == ExitStatus::kPass ? kAdpStoppedApplicationExit : 0x20024u)));
  for (;;) asm volatile("wfi");
}

}  // namespace didslam::firmware
