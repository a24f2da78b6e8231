// Reset and fault handling of the firmware on a Cortex-M (ARMv7-M) core: the
// vector table, the reset sequence and one handler for every CPU fault.
//
// The reset sequence, in this order and for these reasons:
//   1. enable the FPU (CPACR CP10/CP11, then dsb/isb): the code is built for
//      the hard-float ABI and may touch VFP registers anywhere; before this
//      the first VFP instruction is a UsageFault (qemu reports "Lockup");
//   2. paint the stack, before anything deep uses it (stack_watermark.hpp);
//   3. copy .data from flash and zero .bss;
//   4. open the semihosting console (semihosting.hpp);
//   5. run the static constructors (__libc_init_array), then main, and hand
//      main's status to the host.
#include <cstdint>
#include <cstring>

#include "console_line.hpp"
#include "semihosting.hpp"
#include "stack_watermark.hpp"

extern "C" {
// From mps2.ld.
extern std::uint32_t __stack_top[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __data_load[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];

void __libc_init_array(void);
int main(void);

// __libc_init_array calls _init; with -nostartfiles no crti provides it,
// and this firmware has nothing to run there.
void _init(void) {}
void _fini(void) {}

[[noreturn]] void Reset_Handler(void);
[[noreturn]] void resetContinue(void);
[[noreturn]] void faultHandler(void);
[[noreturn]] void faultReport(const std::uint32_t* frame);
}

namespace {

using Handler = void (*)(void);

// ARMv7-M: the initial stack pointer, then 15 system exceptions. The MPS2
// boards' device interrupts are never enabled by this firmware, so the table
// stops after SysTick.
__attribute__((section(".vectors"), used)) const Handler kVectors[16] = {
    reinterpret_cast<Handler>(__stack_top),
    Reset_Handler,
    faultHandler,  // NMI
    faultHandler,  // HardFault
    faultHandler,  // MemManage
    faultHandler,  // BusFault
    faultHandler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    faultHandler,  // SVCall
    faultHandler,  // DebugMonitor
    nullptr,
    faultHandler,  // PendSV
    faultHandler,  // SysTick
};

const char* exceptionName(unsigned number) {
  switch (number) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    case 11: return "SVCall";
    case 12: return "DebugMonitor";
    case 14: return "PendSV";
    case 15: return "SysTick";
    default: return "exception";
  }
}

}  // namespace

// Naked: nothing may run before the FPU is on, not even a compiler-made
// prologue that could save VFP registers.
extern "C" __attribute__((naked)) void Reset_Handler(void) {
  asm volatile(
      "movw r0, #0xED88\n"  // CPACR = 0xE000ED88
      "movt r0, #0xE000\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"  // CP10 and CP11: full access
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b resetContinue\n");
}

extern "C" void resetContinue(void) {
  didslam::firmware::paintStack();
  const std::size_t data_bytes = static_cast<std::size_t>(
      reinterpret_cast<std::uintptr_t>(__data_end) - reinterpret_cast<std::uintptr_t>(__data_start));
  std::memcpy(__data_start, __data_load, data_bytes);
  const std::size_t bss_bytes = static_cast<std::size_t>(
      reinterpret_cast<std::uintptr_t>(__bss_end__) - reinterpret_cast<std::uintptr_t>(__bss_start__));
  std::memset(__bss_start__, 0, bss_bytes);
  didslam::firmware::consoleInit();
  __libc_init_array();
  // Calling main is what start-up code is for; ISO C++ forbids it elsewhere.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"
  const int status = main();
#pragma GCC diagnostic pop
  didslam::firmware::exitToHost(static_cast<didslam::firmware::ExitStatus>(status));
}

// Every fault ends the run with a line naming it and the faulting pc (the
// stacked return address), then ExitStatus::kFault — instead of qemu's lockup.
// Naked, so the stack pointer read is the exception frame's: EXC_RETURN bit 2
// in lr tells which stack the frame went to.
extern "C" __attribute__((naked)) void faultHandler(void) {
  asm volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b faultReport\n");
}

extern "C" void faultReport(const std::uint32_t* frame) {
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  const unsigned number = ipsr & 0x1FFu;
  // Configurable Fault Status Register: which fault, and why.
  const volatile std::uint32_t* const cfsr = reinterpret_cast<const volatile std::uint32_t*>(0xE000ED28u);
  didslam::firmware::ConsoleLine()
      .text("firmware: ")
      .text(exceptionName(number))
      .text(" (exception ")
      .integer(static_cast<long>(number))
      .text(") at pc 0x")
      .hex(frame[6])
      .text(", CFSR 0x")
      .hex(*cfsr)
      .print();
  didslam::firmware::exitToHost(didslam::firmware::ExitStatus::kFault);
}
