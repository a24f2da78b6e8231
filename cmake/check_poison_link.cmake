# Runs the bare-metal poison link and explains its result (SPEC §11, STYLE 7).
#
#   cmake -DBUILD_DIR=<dir> -DTARGET=<exe target> -DMAP=<map file> [-DSIZE=<size tool>]
#         -P check_poison_link.cmake
#
# The target links the whole core archive with every heap/exception symbol
# --wrap'ed to an undefined __wrap_* symbol, so the link fails on any such
# reference. On failure this prints, for each offending reference, the object
# that makes it and — from the linker map — the chain of archive members that
# pulled that object in, back to the core object responsible.
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/script_args.cmake)
didslam_require_vars(check_poison_link BUILD_DIR TARGET MAP)

didslam_build_target(${BUILD_DIR} ${TARGET} rc out)

if(rc EQUAL 0)
  set(size_text "")
  if(DEFINED SIZE AND EXISTS "${SIZE}" AND DEFINED ELF AND EXISTS "${ELF}")
    execute_process(COMMAND ${SIZE} ${ELF} OUTPUT_VARIABLE size_text)
    string(STRIP "${size_text}" size_text)
  endif()
  message(STATUS "check_poison_link: PASS — ${TARGET} links the whole core with every heap/exception symbol poisoned")
  if(size_text)
    message(STATUS "check_poison_link: ${size_text}")
  endif()
  return()
endif()

# ---- Explain the failure ----
# Who pulled which archive member in: "member\n    by-file (symbol)".
set(pulled_by_keys "")
if(EXISTS "${MAP}")
  file(STRINGS "${MAP}" map_lines)
  set(member "")
  foreach(line IN LISTS map_lines)
    if(line MATCHES "^(Allocating common symbols|Discarded input sections|Memory Configuration)")
      break()
    endif()
    if(line MATCHES "^([^ ][^ ]*\\))[ ]+(.*) \\(([^()]*)\\)$")
      set(member "")
      string(MD5 key "${CMAKE_MATCH_1}")
      set(by_${key} "${CMAKE_MATCH_2} (${CMAKE_MATCH_3})")
    elseif(line MATCHES "^([^ ].*\\))$")
      set(member "${CMAKE_MATCH_1}")
    elseif(member AND line MATCHES "^[ ]+(.*) \\(([^()]*)\\)$")
      string(MD5 key "${member}")
      set(by_${key} "${CMAKE_MATCH_1} (${CMAKE_MATCH_2})")
      set(member "")
    endif()
  endforeach()
endif()

string(REPLACE ";" "\\;" out "${out}")
string(REPLACE "\n" ";" out_lines "${out}")
set(object "")
set(reported "")
foreach(line IN LISTS out_lines)
  if(line MATCHES "ld: (.*\\)): in function")
    set(object "${CMAKE_MATCH_1}")
  endif()
  if(line MATCHES "ld: ([^ :]*\\)):.*undefined references? to `([^']*)'")
    set(object "${CMAKE_MATCH_1}")
  endif()
  if(line MATCHES "undefined references? to `([^']*)'")
    set(sym "${CMAKE_MATCH_1}")
    set(entry "${object} -> ${sym}")
    if(entry IN_LIST reported)
      continue()
    endif()
    list(APPEND reported "${entry}")
    if(sym MATCHES "^__wrap_(.*)$")
      set(what "poisoned ${CMAKE_MATCH_1}")
    else()
      set(what "unresolved ${sym}")
    endif()
    # Follow the map back to an object given on the command line.
    set(chain "")
    set(cur "${object}")
    foreach(depth RANGE 8)
      string(MD5 key "${cur}")
      if(NOT DEFINED by_${key} OR by_${key} MATCHES "whole-archive")
        break()
      endif()
      set(chain "${chain} <- ${by_${key}}")
      string(REGEX REPLACE " \\([^()]*\\)$" "" cur "${by_${key}}")
    endforeach()
    # Archive members of the toolchain's own libraries: drop their directory.
    set(text "${what} referenced by ${object}${chain}")
    string(REGEX REPLACE "[^ ]*/([^/ ]+\\.a\\()" "\\1" text "${text}")
    message("check_poison_link: ${text}")
  endif()
endforeach()
list(LENGTH reported n)
message("check_poison_link: FAIL — ${TARGET} does not link (${n} offending references; map: ${MAP})")
message(FATAL_ERROR "check_poison_link: FAIL")
