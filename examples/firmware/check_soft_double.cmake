# Which functions of the firmware image call double-precision software: the
# libgcc soft-double helpers (__aeabi_dadd, __aeabi_dmul, __aeabi_f2d, ...)
# and the double libm functions (sin, sqrt, exp, ...). On a Cortex-M4 (no
# double in hardware) each is a cost the float configuration must not pay per
# frame. Reads the disassembly of the linked image (after --gc-sections), so
# only code the firmware really contains is counted.
#
# Callers are sorted into: the engine (didslam:: but not sim or firmware),
# the simulation port (didslam::sim, the renderer standing in for a sensor)
# and the firmware's own reporting. The test fails if an engine function
# outside ALLOWED (regular expressions of functions run only at init, not per
# frame) calls any of them.
#
#   cmake -DOBJDUMP=<arm-none-eabi-objdump> -DELF=<image> "-DALLOWED=<regex;...>"
#         -P check_soft_double.cmake
cmake_minimum_required(VERSION 3.20)

foreach(var OBJDUMP ELF)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "check_soft_double: ${var} is not set")
  endif()
endforeach()
execute_process(COMMAND ${OBJDUMP} -d -C --no-show-raw-insn ${ELF}
  RESULT_VARIABLE rc OUTPUT_VARIABLE dis)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_soft_double: ${OBJDUMP} failed on ${ELF}")
endif()
# Semicolons and brackets inside demangled names would split CMake lists.
string(REPLACE ";" "," dis "${dis}")
string(REPLACE "[" "(" dis "${dis}")
string(REPLACE "]" ")" dis "${dis}")
string(REPLACE "\n" ";" lines "${dis}")

set(helper_regex "__aeabi_(d[a-z0-9]*|[a-z0-9]+2d)|sin|cos|tan|asin|acos|atan|atan2|exp|log|log10|pow|sqrt|floor|ceil|round|lround|llround|fmod|hypot|cbrt")
set(function "")
set(engine "")
set(sim "")
set(firmware "")
set(other "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-f]+ <(.*)>:$")
    set(function "${CMAKE_MATCH_1}")
  elseif(line MATCHES "\t(bl|b|b\\.w)[ \t]+[0-9a-f]+ <(${helper_regex})>$")
    set(entry "${function} -> ${CMAKE_MATCH_2}")
    if(function MATCHES "^(__aeabi_|__ieee754|__kernel|__math|_arm_|__adddf3|__muldf3|__divdf3|__subdf3|__fix|__float|__extend|__trunc|__gedf2|__ledf2|__eqdf2|__nedf2|__cmpdf2|__unorddf2)"
       OR function MATCHES "^(${helper_regex}|scalbn|nan|fabs|frexp|ldexp|__fpclassify)$")
      continue()  # inside the soft-double library itself
    elseif(function MATCHES "didslam::sim::")
      list(APPEND sim "${entry}")
    elseif(function MATCHES "didslam::firmware::|^main$|^didslam::logSink|^\\(anonymous namespace\\)::")
      list(APPEND firmware "${entry}")
    elseif(function MATCHES "didslam::")
      list(APPEND engine "${entry}")
    else()
      list(APPEND other "${entry}")
    endif()
  endif()
endforeach()
foreach(group engine sim firmware other)
  list(REMOVE_DUPLICATES ${group})
  list(LENGTH ${group} n)
  message(STATUS "check_soft_double: ${group}: ${n} call sites (function -> helper)")
  foreach(entry IN LISTS ${group})
    message(STATUS "check_soft_double:   ${entry}")
  endforeach()
endforeach()

set(offending "")
foreach(entry IN LISTS engine)
  set(allowed OFF)
  foreach(re IN LISTS ALLOWED)
    if(entry MATCHES "${re}")
      set(allowed ON)
    endif()
  endforeach()
  if(NOT allowed)
    list(APPEND offending "${entry}")
  endif()
endforeach()
if(offending)
  string(REPLACE ";" "\n  " offending "${offending}")
  message(FATAL_ERROR "check_soft_double: FAIL — engine code outside the init-only list calls double software:\n  ${offending}")
endif()
message(STATUS "check_soft_double: PASS — no per-frame engine function calls double-precision software")
