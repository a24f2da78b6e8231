# Runs the firmware image in the board emulator and decides the test on BOTH
# its exit status and its pass line (ctest's PASS_REGULAR_EXPRESSION alone
# would ignore the exit status).
#
#   cmake "-DEMULATOR=<qemu-system-arm;...;-kernel>" -DELF=<image> -DTIMEOUT=<s>
#         "-DPASS_LINE=<text>" -P run_firmware.cmake
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/script_args.cmake)
didslam_require_vars(run_firmware EMULATOR ELF TIMEOUT PASS_LINE)
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "run_firmware: FAIL — no image ${ELF} (build the firmware first)")
endif()

didslam_run_timed("${EMULATOR};${ELF}" ${TIMEOUT} rc out err seconds)
# The console first, so a failure is explained by the firmware's own lines.
message("${out}")
if(NOT err STREQUAL "")
  message("run_firmware: emulator stderr:\n${err}")
endif()

string(FIND "${out}" "${PASS_LINE}" at)
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "run_firmware: FAIL — exit status '${rc}' after ${seconds} s "
                      "(0 pass, 1 bound missed, 2 setup failed, 3 assert, 4 CPU fault; 134 qemu lockup)")
endif()
if(at EQUAL -1)
  message(FATAL_ERROR "run_firmware: FAIL — exit status 0 but no line '${PASS_LINE}' (${seconds} s)")
endif()
message(STATUS "run_firmware: PASS — exit status 0 and '${PASS_LINE}' in ${seconds} s of emulation")
