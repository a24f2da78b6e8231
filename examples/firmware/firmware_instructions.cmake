# Instructions per frame on the Cortex-M (issue 15, item 4): runs the firmware
# image under qemu with -icount shift=0 (the emulated clock advances 1 ns per
# guest instruction, so the firmware's timer counts instructions), then reads
# the firmware's fixed-format "instructions:" lines and prints the mean and
# worst instructions per processFrame with the frame rate they imply at
# CLOCK_MHZ under a stated cycles-per-instruction range.
#
#   cmake "-DEMULATOR=<qemu-system-arm;...;-icount;shift=0;-kernel>" -DELF=<image>
#         -DTIMEOUT=<s> [-DCLOCK_MHZ=480] [-DCPI_LOW_X10=10] [-DCPI_HIGH_X10=20]
#         [-DCALIBRATION_TOLERANCE_PPM=10000] [-DCONSOLE=<file>] -P firmware_instructions.cmake
#
# CONSOLE, if given, receives the whole console: its frame lines end in each
# frame's own instruction count.
#
# Not a timed test: it fails only if the run fails (exit status or pass
# line), a count is missing or not positive, or the calibration loop of a
# known instruction count measures more than CALIBRATION_TOLERANCE_PPM away
# from it (then the timer does not count instructions and no figure is valid).
#
# The CPI range is an assumption, not a measurement. The Cortex-M7 has a
# six-stage, in-order, dual-issue pipeline (Arm's Cortex-M7 launch material:
# at most two instructions per cycle, CPI >= 0.5, only for some pairs); this
# float code with dependent multiply-add chains, loads and branches is taken
# as about one instruction per cycle (CPI 1, from zero-wait-state TCM), and
# CPI 2 as a conservative bound for flash wait states, cache misses and the
# multi-cycle VDIV/VSQRT. On the Cortex-M4 (three-stage, single-issue) CPI 1
# is the best case. Only a cycle counter on real silicon (DWT CYCCNT) can
# replace the assumption: qemu models no pipeline, so nothing in it counts cycles.
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/script_args.cmake)
didslam_require_vars(firmware_instructions EMULATOR ELF TIMEOUT)
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "firmware_instructions: FAIL — no image ${ELF} (build the firmware first)")
endif()
if(NOT EMULATOR MATCHES "-icount;shift=0")
  message(FATAL_ERROR "firmware_instructions: the emulator must run with -icount shift=0: ${EMULATOR}")
endif()
if(NOT DEFINED CLOCK_MHZ)
  set(CLOCK_MHZ 480)
endif()
if(NOT DEFINED CPI_LOW_X10)
  set(CPI_LOW_X10 10)
endif()
if(NOT DEFINED CPI_HIGH_X10)
  set(CPI_HIGH_X10 20)
endif()
if(NOT DEFINED CALIBRATION_TOLERANCE_PPM)
  set(CALIBRATION_TOLERANCE_PPM 10000)  # 1 %
endif()
set(PASS_LINE "didslam firmware: PASS")

didslam_run_timed("${EMULATOR};${ELF}" ${TIMEOUT} rc out err seconds)

string(FIND "${out}" "${PASS_LINE}" at)
if(NOT rc STREQUAL "0" OR at EQUAL -1)
  message("${out}")
  if(NOT err STREQUAL "")
    message("firmware_instructions: emulator stderr:\n${err}")
  endif()
  message(FATAL_ERROR "firmware_instructions: FAIL — the run itself failed (exit status '${rc}', "
                      "pass line ${at}) after ${seconds} s: its counts are not reported")
endif()

if(DEFINED CONSOLE AND NOT CONSOLE STREQUAL "")
  file(WRITE "${CONSOLE}" "${out}")
endif()

# The firmware's own lines, verbatim, for the log.
string(REGEX MATCHALL "instructions: [^\n]*" lines "${out}")
foreach(line IN LISTS lines)
  message(STATUS "${line}")
endforeach()

if(NOT out MATCHES "instructions: processFrame mean ([0-9]+) worst ([0-9]+) at frame ([0-9]+) best ([0-9]+) over ([0-9]+) frames, init ([0-9]+)")
  message(FATAL_ERROR "firmware_instructions: FAIL — no 'instructions: processFrame ...' line")
endif()
set(mean ${CMAKE_MATCH_1})
set(worst ${CMAKE_MATCH_2})
set(worst_frame ${CMAKE_MATCH_3})
set(best ${CMAKE_MATCH_4})
set(frames ${CMAKE_MATCH_5})
set(init ${CMAKE_MATCH_6})
if(NOT out MATCHES "instructions: calibration loop known ([0-9]+) measured ([0-9]+) ratio ([0-9.]+)")
  message(FATAL_ERROR "firmware_instructions: FAIL — no 'instructions: calibration loop ...' line")
endif()
set(known ${CMAKE_MATCH_1})
set(measured ${CMAKE_MATCH_2})
set(ratio ${CMAKE_MATCH_3})

# The median frame, from the frame lines of the frames processed (status ok:
# the refused frame's line has no error_mm).
string(REGEX MATCHALL "error_mm [-0-9.]+ instructions [0-9]+" per_frame "${out}")
list(TRANSFORM per_frame REPLACE "^.* instructions " "")
list(SORT per_frame COMPARE NATURAL)
list(LENGTH per_frame n_per_frame)
set(median 0)
if(n_per_frame GREATER 0)
  math(EXPR mid "${n_per_frame} / 2")
  list(GET per_frame ${mid} median)
endif()

set(failed "")
if(NOT n_per_frame EQUAL frames)
  string(APPEND failed " ${n_per_frame} frame lines with a count, ${frames} frames counted;")
endif()
if(mean LESS_EQUAL 0 OR worst LESS_EQUAL 0 OR frames LESS_EQUAL 0)
  string(APPEND failed " counts not positive (mean ${mean}, worst ${worst}, ${frames} frames);")
endif()
# |measured - known| in parts per million of known (64-bit integer math).
math(EXPR diff "${measured} - ${known}")
if(diff LESS 0)
  math(EXPR diff "0 - ${diff}")
endif()
math(EXPR ppm "${diff} * 1000000 / ${known}")
if(ppm GREATER CALIBRATION_TOLERANCE_PPM)
  string(APPEND failed " calibration loop measured ${measured} against ${known} known (${ppm} ppm, "
                       "tolerance ${CALIBRATION_TOLERANCE_PPM} ppm): the timer does not count instructions;")
endif()

# Frames per second, one decimal, at CLOCK_MHZ: f * 1e6 / (instructions * CPI).
function(fps_x10 out instructions cpi_x10)
  math(EXPR v "${CLOCK_MHZ} * 1000000 * 100 / (${instructions} * ${cpi_x10})")
  math(EXPR whole "${v} / 10")
  math(EXPR tenth "${v} % 10")
  set(${out} "${whole}.${tenth}" PARENT_SCOPE)
endfunction()
function(millions out instructions)
  math(EXPR v "(${instructions} + 5000) / 10000")
  math(EXPR whole "${v} / 100")
  math(EXPR frac "${v} % 100")
  if(frac LESS 10)
    set(frac "0${frac}")
  endif()
  set(${out} "${whole}.${frac}" PARENT_SCOPE)
endfunction()
fps_x10(mean_fast ${mean} ${CPI_LOW_X10})
fps_x10(mean_slow ${mean} ${CPI_HIGH_X10})
fps_x10(worst_fast ${worst} ${CPI_LOW_X10})
fps_x10(worst_slow ${worst} ${CPI_HIGH_X10})
millions(mean_m ${mean})
millions(worst_m ${worst})
millions(init_m ${init})
millions(median_m ${median})
fps_x10(median_fast ${median} ${CPI_LOW_X10})
fps_x10(median_slow ${median} ${CPI_HIGH_X10})
math(EXPR cpi_low_whole "${CPI_LOW_X10} / 10")
math(EXPR cpi_low_tenth "${CPI_LOW_X10} % 10")
math(EXPR cpi_high_whole "${CPI_HIGH_X10} / 10")
math(EXPR cpi_high_tenth "${CPI_HIGH_X10} % 10")

message(STATUS "firmware_instructions: processFrame mean ${mean_m} M instructions, median ${median_m} M, "
               "worst ${worst_m} M (frame ${worst_frame}) over ${frames} frames; init ${init_m} M")
message(STATUS "firmware_instructions: at ${CLOCK_MHZ} MHz and CPI ${cpi_low_whole}.${cpi_low_tenth}-"
               "${cpi_high_whole}.${cpi_high_tenth}: mean ${mean_fast}-${mean_slow} fps, median frame "
               "${median_fast}-${median_slow} fps, worst frame "
               "${worst_fast}-${worst_slow} fps (CPI assumed, not measured)")
message(STATUS "firmware_instructions: calibration loop ${measured} measured / ${known} known = ${ratio} "
               "(${ppm} ppm off; the timer's resolution is one tick)")
if(NOT failed STREQUAL "")
  message(FATAL_ERROR "firmware_instructions: FAIL —${failed}")
endif()
message(STATUS "firmware_instructions: PASS — ${seconds} s of emulation")
