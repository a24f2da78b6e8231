# The bare-metal firmware example (issue 6): the real engine on a Cortex-M7
# (mps2-an500) or Cortex-M4 (mps2-an386) under qemu-system-arm, in the
# microcontroller configuration of mcu_capacities.cmake. Tests, each named
# for its core (<core> = DIDSLAM_CORE_NAME: cortex_m7, cortex_m4):
#   firmware_<core>_run              runs the image in qemu: exit status 0 AND the pass line
#   firmware_<core>_instructions     the same run under qemu -icount shift=0: instructions per
#                                    frame, checked against a known loop (M7; M4 on request)
#   firmware_<core>_footprint        sizes from the ELF against the RAM / flash budget: 160 KiB
#                                    each in MinSizeRel (CI's build), 256 KiB otherwise
#   firmware_<core>_heap_stub_negative_control  a program that allocates must fail to link
#   firmware_<core>_no_soft_double   (Cortex-M4 only) engine code calls no __aeabi_d* helper

# The firmware's figures and budget are of one configuration; in a build with
# other capacities it is not built (and says so) rather than run out of RAM.
set(_fw_expected DIDSLAM_MAX_FEATURES=16 DIDSLAM_MAX_PAIRS=16 DIDSLAM_MAX_IMAGE_WIDTH=320
                 DIDSLAM_MAX_IMAGE_HEIGHT=240)
foreach(pair IN LISTS _fw_expected)
  string(REPLACE "=" ";" kv "${pair}")
  list(GET kv 0 key)
  list(GET kv 1 value)
  if(NOT "${${key}}" STREQUAL "${value}")
    message(STATUS "didslam firmware: NOT BUILT — ${key} is ${${key}}, the firmware needs ${value}; "
                   "configure with -C examples/firmware/mcu_capacities.cmake")
    return()
  endif()
endforeach()

include(${CMAKE_CURRENT_SOURCE_DIR}/heap_stub.cmake)

# Bytes of stack the linker script reserves (mps2.ld). The high-water mark
# measured over the whole M7 run is 5.6 KB (rendering, engine, printing);
# 16 KiB leaves margin for another compiler's frames.
set(DIDSLAM_FIRMWARE_STACK_SIZE 16384 CACHE STRING "firmware stack, bytes")

# The board support: startup, console, stack watermark. Shared by the
# firmware and the heap stub's negative control so both link the same way.
add_library(didslam_firmware_board OBJECT
  startup.cpp
  semihosting.cpp
  console_line.cpp
  stack_watermark.cpp)

set(_fw_compile_options
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
  -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections
  $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
target_compile_options(didslam_firmware_board PRIVATE ${_fw_compile_options})

function(didslam_firmware_link target)
  target_link_options(${target} PRIVATE
    # Own start-up code (startup.cpp) and semihosting (semihosting.cpp):
    # no crt0, no librdimon, no system-call stubs — a libc function that
    # needs a system call fails to link.
    -nostartfiles
    -T ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld
    "LINKER:--defsym=FIRMWARE_STACK_SIZE=${DIDSLAM_FIRMWARE_STACK_SIZE}"
    "LINKER:--gc-sections"
    "LINKER:-Map=${CMAKE_CURRENT_BINARY_DIR}/${target}.map")
  set_target_properties(${target} PROPERTIES SUFFIX ".elf"
    LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld)
  didslam_firmware_heap_stub(${target})
endfunction()

add_executable(didslam_firmware
  main.cpp
  sinks.cpp
  instruction_counter.cpp
  frame_buffer_camera.cpp
  simulated_camera_dma.cpp
  $<TARGET_OBJECTS:didslam_firmware_board>)
target_compile_options(didslam_firmware PRIVATE ${_fw_compile_options})
target_link_libraries(didslam_firmware PRIVATE didslam::core didslam::port_sim)
didslam_firmware_link(didslam_firmware)

find_program(DIDSLAM_SIZE NAMES arm-none-eabi-size REQUIRED)
find_program(DIDSLAM_FW_NM NAMES arm-none-eabi-nm REQUIRED)
find_program(DIDSLAM_FW_OBJDUMP NAMES arm-none-eabi-objdump REQUIRED)
# Printed on every build: the image's sections as arm-none-eabi-size has them.
add_custom_command(TARGET didslam_firmware POST_BUILD
  COMMAND ${DIDSLAM_SIZE} $<TARGET_FILE:didslam_firmware>
  VERBATIM)

# ---- Tests ----
if(NOT DIDSLAM_BUILD_TESTS)
  return()
endif()
# Every test names the core it runs on (issue 15: no "m7" in an M4 test):
# firmware_<core>_run, …, from the toolchain file's DIDSLAM_CORE_NAME
# (cortex_m7, cortex_m4), as the poison-link proofs of tests/bare_metal do.
if(NOT DIDSLAM_CORE_NAME)
  set(DIDSLAM_CORE_NAME bare_metal)
endif()
set(_fw_test firmware_${DIDSLAM_CORE_NAME})
if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
  message(STATUS "didslam firmware: no CMAKE_CROSSCOMPILING_EMULATOR (qemu-system-arm): the run test is not registered")
else()
  # ctest's PASS_REGULAR_EXPRESSION ignores the exit status: the wrapper
  # checks both, and prints the whole console either way.
  add_test(NAME ${_fw_test}_run
    COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
            -DELF=$<TARGET_FILE:didslam_firmware> -DTIMEOUT=1500
            "-DPASS_LINE=didslam firmware: PASS"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_firmware.cmake)
  # Measured: 88 s of CPU on the M7 and ~110 s on the M4 (452 s and 380 s
  # of wall time on a loaded 2-core machine); the limits allow more load.
  set_tests_properties(${_fw_test}_run PROPERTIES TIMEOUT 1600)

  # Instructions per frame: the same image under -icount shift=0 (one
  # emulated ns per instruction; the firmware's timer then counts them),
  # inserted before the emulator's last word, -kernel. A second qemu run of
  # the whole firmware (measured on the M7: 38 s of wall time beside
  # firmware_<core>_run's 30 s on a quiet machine, 282 s at load 11 on 2 cores — the
  # counts were the same), so by
  # default on the Cortex-M7 only, the issue's target; ON registers it on
  # the M4 too. Not a timed test (firmware_instructions.cmake).
  # CLOCK_MHZ: the clock the frame rate is quoted at — 480 MHz for the M7
  # (issue 15: an STM32H7-class part), 168 MHz for the M4 (STM32F4-class).
  set(_fw_instructions_default OFF)
  set(_fw_clock_mhz 168)
  if(DIDSLAM_CORE_NAME STREQUAL "cortex_m7")
    set(_fw_instructions_default ON)
    set(_fw_clock_mhz 480)
  endif()
  option(DIDSLAM_FIRMWARE_INSTRUCTIONS "register firmware_<core>_instructions (qemu -icount shift=0)"
         ${_fw_instructions_default})
  if(DIDSLAM_FIRMWARE_INSTRUCTIONS)
    set(_fw_icount_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
    list(POP_BACK _fw_icount_emulator _fw_kernel)
    list(APPEND _fw_icount_emulator -icount shift=0 ${_fw_kernel})
    add_test(NAME ${_fw_test}_instructions
      COMMAND ${CMAKE_COMMAND} "-DEMULATOR=${_fw_icount_emulator}"
              -DELF=$<TARGET_FILE:didslam_firmware> -DTIMEOUT=1500 -DCLOCK_MHZ=${_fw_clock_mhz}
              -DCONSOLE=${CMAKE_CURRENT_BINARY_DIR}/firmware_instructions.console
              -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware_instructions.cmake)
    set_tests_properties(${_fw_test}_instructions PROPERTIES TIMEOUT 1600 LABELS benchmark)
  endif()
endif()

# The budget: issue 15's 160 KiB of RAM and of flash for the image built for
# size (MinSizeRel, -Os: how CI builds it), the board's 256 KiB for a build
# optimised for speed (Release, -O3: some 45 KB more code on the same engine).
if(CMAKE_BUILD_TYPE STREQUAL "MinSizeRel")
  set(_fw_budget 163840)
else()
  set(_fw_budget 262144)
endif()
add_test(NAME ${_fw_test}_footprint
  COMMAND ${CMAKE_COMMAND} -DSIZE=${DIDSLAM_SIZE} -DNM=${DIDSLAM_FW_NM}
          -DELF=$<TARGET_FILE:didslam_firmware> -DRAM_BUDGET=${_fw_budget} -DFLASH_BUDGET=${_fw_budget}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_footprint.cmake)

# Negative control of the heap stub: not part of `all`; the test builds it
# and passes only if the link fails naming every allocation entry point.
add_executable(didslam_firmware_heap_negative heap_negative_main.cpp $<TARGET_OBJECTS:didslam_firmware_board>)
target_compile_options(didslam_firmware_heap_negative PRIVATE -fno-exceptions -fno-rtti)
didslam_firmware_link(didslam_firmware_heap_negative)
set_target_properties(didslam_firmware_heap_negative PROPERTIES EXCLUDE_FROM_ALL ON)
add_test(NAME ${_fw_test}_heap_stub_negative_control
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=didslam_firmware_heap_negative
          "-DEXPECT=__wrap_malloc;__wrap__malloc_r;__wrap__sbrk;__wrap__Znwj;__wrap__ZnwjRKSt9nothrow_t;__wrap__ZnajRKSt9nothrow_t"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_link_fails.cmake)
# It drives the build tool in this tree, as the poison-link proofs do.
set_tests_properties(${_fw_test}_heap_stub_negative_control PROPERTIES RESOURCE_LOCK didslam_build_tree)

# On a single-precision FPU (Cortex-M4 fpv4-sp-d16) double is software: the
# float engine must not call it per frame. The test walks the image's call
# graph from Engine::processFrame; KNOWN lists per-frame uses still accepted
# (none: dt, the stage times, pixel rounding and HOHCT's budget test are
# float or integer), so any new one fails the test. The renderer and the
# firmware's own reporting use double on purpose (the test counts them).
if(CMAKE_CXX_FLAGS MATCHES "-mfpu=fpv[45]-sp")
  add_test(NAME ${_fw_test}_no_soft_double
    COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${DIDSLAM_FW_OBJDUMP} -DELF=$<TARGET_FILE:didslam_firmware>
            "-DROOT=^didslam::Engine<.*>::processFrame\\(" -DKNOWN=
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_soft_double.cmake)
  # Negative control: the same walk from Engine::init (the metric start runs
  # once and may use double: PnP, the candidates' wait in nanoseconds) must
  # find sites and fail (the script's exit status is the test's; the line
  # proves why).
  add_test(NAME ${_fw_test}_no_soft_double_negative_control
    COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${DIDSLAM_FW_OBJDUMP} -DELF=$<TARGET_FILE:didslam_firmware>
            "-DROOT=^didslam::Engine<.*>::init\\(" -DKNOWN=
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_soft_double.cmake)
  set_tests_properties(${_fw_test}_no_soft_double_negative_control PROPERTIES
    PASS_REGULAR_EXPRESSION "FAIL — [1-9][0-9]* per-frame engine function")
endif()
