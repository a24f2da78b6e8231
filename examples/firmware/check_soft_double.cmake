# Which code of the firmware image calls double-precision software: the libgcc
# soft-double helpers (__aeabi_dadd, __aeabi_dmul, __aeabi_f2d, ...) and the
# double libm functions (sin, sqrt, floor, ...). On a Cortex-M4 (no double in
# hardware) each is a cost the float configuration should not pay per frame.
#
# Reads the disassembly of the linked image (after --gc-sections), builds its
# call graph (bl / b.w to a function's start) and walks it from the engine's
# per-frame entry point (ROOT), not into the helpers: every function reached
# that calls a helper is a per-frame soft-double site. Sites matching KNOWN
# (regular expressions, each a documented, still unfixed use in the core) are
# listed as such; any other per-frame site fails the test, so a new one is a
# visible, reviewed change. The renderer (didslam::sim) and the firmware's own
# reporting use double on purpose and are only counted.
#
#   cmake -DOBJDUMP=<arm-none-eabi-objdump> -DELF=<image> "-DROOT=<regex>"
#         "-DKNOWN=<regex;...>" -P check_soft_double.cmake
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/script_args.cmake)
didslam_require_vars(check_soft_double OBJDUMP ELF ROOT)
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

set(helper_regex "^(__aeabi_(d[a-z0-9]*|[a-z0-9]+2d)|sin|cos|tan|asin|acos|atan|atan2|exp|log|log10|pow|sqrt|floor|ceil|round|lround|llround|fmod|hypot|cbrt)$")
# The soft-double library's own internals: not callers worth listing.
set(library_regex "^(__aeabi_|__ieee754|__kernel|__math|_arm_|__[a-z]+df[0-9]|__fix|__float|__extend|__trunc|__fpclassify|scalbn|nan|fabs|frexp|ldexp)")

set(function "")
set(functions "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-f]+ <(.*)>:$")
    set(function "${CMAKE_MATCH_1}")
    string(MD5 key "${function}")
    set(name_${key} "${function}")
    list(APPEND functions ${key})
  elseif(function AND line MATCHES "\t(bl|blx|b|b\\.w)[ \t]+[0-9a-f]+ <(.*)>$")
    set(callee "${CMAKE_MATCH_2}")
    # "<f+0x12>" is a branch inside a function, not a call.
    if(NOT callee MATCHES "\\+0x[0-9a-f]+$" AND NOT callee STREQUAL function)
      string(MD5 ckey "${callee}")
      list(APPEND calls_${key} ${ckey})
      set(name_${ckey} "${callee}")
    endif()
  endif()
endforeach()

# Breadth-first from the roots, not into helpers or the library.
set(queue "")
foreach(key IN LISTS functions)
  if(name_${key} MATCHES "${ROOT}")
    list(APPEND queue ${key})
    set(seen_${key} ON)
  endif()
endforeach()
if(queue STREQUAL "")
  message(FATAL_ERROR "check_soft_double: FAIL — no function matching '${ROOT}' in ${ELF}")
endif()
set(reached "")
while(queue)
  list(POP_FRONT queue key)
  list(APPEND reached ${key})
  foreach(c IN LISTS calls_${key})
    if(NOT seen_${c} AND NOT name_${c} MATCHES "${helper_regex}" AND NOT name_${c} MATCHES "${library_regex}")
      set(seen_${c} ON)
      list(APPEND queue ${c})
    endif()
  endforeach()
endwhile()
list(LENGTH reached n_reached)

set(known_sites "")
set(new_sites "")
foreach(key IN LISTS reached)
  set(helpers "")
  foreach(c IN LISTS calls_${key})
    if(name_${c} MATCHES "${helper_regex}")
      list(APPEND helpers "${name_${c}}")
    endif()
  endforeach()
  if(helpers)
    list(REMOVE_DUPLICATES helpers)
    string(REPLACE ";" " " helpers "${helpers}")
    set(site "${name_${key}} -> ${helpers}")
    set(is_known OFF)
    foreach(re IN LISTS KNOWN)
      if(name_${key} MATCHES "${re}")
        set(is_known ON)
      endif()
    endforeach()
    if(is_known)
      list(APPEND known_sites "${site}")
    else()
      list(APPEND new_sites "${site}")
    endif()
  endif()
endforeach()

# Everything else in the image that calls double software, for the record.
set(n_sim 0)
set(n_firmware 0)
set(n_other 0)
foreach(key IN LISTS functions)
  if(seen_${key} OR name_${key} MATCHES "${library_regex}" OR name_${key} MATCHES "${helper_regex}")
    continue()
  endif()
  foreach(c IN LISTS calls_${key})
    if(name_${c} MATCHES "${helper_regex}")
      if(name_${key} MATCHES "didslam::sim::")
        math(EXPR n_sim "${n_sim} + 1")
      elseif(name_${key} MATCHES "didslam::firmware::|^main$|^didslam::logSink")
        math(EXPR n_firmware "${n_firmware} + 1")
      else()
        math(EXPR n_other "${n_other} + 1")
      endif()
      break()
    endif()
  endforeach()
endforeach()

list(LENGTH known_sites n_known)
list(LENGTH new_sites n_new)
message(STATUS "check_soft_double: ${n_reached} functions reachable from '${ROOT}'; "
               "${n_known} known and ${n_new} other per-frame soft-double sites")
foreach(site IN LISTS known_sites)
  message(STATUS "check_soft_double:   known: ${site}")
endforeach()
foreach(site IN LISTS new_sites)
  message(STATUS "check_soft_double:   NEW:   ${site}")
endforeach()
message(STATUS "check_soft_double: off the per-frame path, functions calling double software: "
               "renderer ${n_sim}, firmware reporting ${n_firmware}, other (init, double instantiations) ${n_other}")
if(new_sites)
  message(FATAL_ERROR "check_soft_double: FAIL — ${n_new} per-frame engine function(s) call double software (NEW above)")
endif()
message(STATUS "check_soft_double: PASS — no per-frame soft-double site beyond the ${n_known} known")
