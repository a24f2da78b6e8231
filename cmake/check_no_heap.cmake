# Link-level proof that a static library neither allocates nor throws
# (SPEC §11, STYLE 7). Run as a script, so it works on the host for every
# build, cross and bare-metal included:
#
#   cmake -DNM=<nm> -DLIBRARY=<lib.a> [-DEXPECT_VIOLATIONS=sym1,sym2] -P check_no_heap.cmake
#
# Lists every object of LIBRARY with `nm --undefined-only` and fails if any
# object references a heap entry point (C, newlib-reentrant, every operator
# new/delete mangling) or the exception runtime. It prints what it checked,
# and each offending object with its symbol.
#
# EXPECT_VIOLATIONS turns it into its own negative control: the script then
# passes only if every listed symbol was reported as an offender.
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/script_args.cmake)
didslam_require_vars(check_no_heap NM LIBRARY)
if(NOT EXISTS "${LIBRARY}")
  message(FATAL_ERROR "check_no_heap: ${LIBRARY} does not exist")
endif()

# Exact names.
set(forbidden_names
  # C allocator
  malloc calloc realloc reallocarray free aligned_alloc posix_memalign memalign
  valloc pvalloc strdup strndup
  # newlib's reentrant allocator (what newlib itself calls)
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  # exception runtime
  __cxa_throw __cxa_allocate_exception __cxa_free_exception __cxa_rethrow
  __cxa_begin_catch __cxa_end_catch __gxx_personality_v0)
# Mangling patterns. size_t is j (32-bit), m (LP64) or y (LLP64):
#   operator new / new[]  : _Znw<size>…, _Zna<size>…  (plain, nothrow, align_val_t)
#   operator delete / [] : _ZdlPv…, _ZdaPv…            (plain, sized, nothrow, aligned)
#   std::__throw_*       : libstdc++'s throwing helpers (_ZSt17__throw_bad_allocv …)
set(forbidden_patterns "^_Zn[wa][jmy]" "^_Zd[la]Pv" "^_ZSt[0-9]+__throw_")

execute_process(COMMAND "${NM}" --undefined-only "${LIBRARY}"
  OUTPUT_VARIABLE nm_out ERROR_VARIABLE nm_err RESULT_VARIABLE nm_rc)
if(NOT nm_rc EQUAL 0)
  message(FATAL_ERROR "check_no_heap: ${NM} failed on ${LIBRARY} (${nm_rc}): ${nm_err}")
endif()

string(REPLACE ";" "\\;" nm_out "${nm_out}")
string(REPLACE "\n" ";" nm_lines "${nm_out}")
set(object "")
set(objects 0)
set(references 0)
set(offenders "")
set(offending_symbols "")
foreach(line IN LISTS nm_lines)
  if(line MATCHES "^([^ \t].*):$")
    set(object "${CMAKE_MATCH_1}")
    math(EXPR objects "${objects} + 1")
  elseif(line MATCHES "^[ \t]+U[ \t]+([^ \t]+)$")
    set(sym "${CMAKE_MATCH_1}")
    # Strip an ELF version suffix (malloc@GLIBC_2.2.5) should one appear.
    string(REGEX REPLACE "@.*$" "" sym "${sym}")
    math(EXPR references "${references} + 1")
    set(bad OFF)
    if(sym IN_LIST forbidden_names)
      set(bad ON)
    else()
      foreach(pattern IN LISTS forbidden_patterns)
        if(sym MATCHES "${pattern}")
          set(bad ON)
        endif()
      endforeach()
    endif()
    if(bad)
      list(APPEND offenders "${object}: ${sym}")
      list(APPEND offending_symbols "${sym}")
    endif()
  endif()
endforeach()

if(objects EQUAL 0)
  message(FATAL_ERROR "check_no_heap: no objects found in ${LIBRARY} — nothing was checked")
endif()

get_filename_component(libname "${LIBRARY}" NAME)
string(REPLACE ";" " " names_text "${forbidden_names}")
string(REPLACE ";" " " patterns_text "${forbidden_patterns}")
message(STATUS "check_no_heap: ${libname}: ${objects} objects, ${references} undefined references checked (nm: ${NM})")
message(STATUS "check_no_heap: forbidden: ${names_text}; patterns ${patterns_text}")

if(DEFINED EXPECT_VIOLATIONS)
  # Comma-separated on the command line (a ";" would split the argument).
  string(REPLACE "," ";" EXPECT_VIOLATIONS "${EXPECT_VIOLATIONS}")
  # Negative control: the check must have caught each expected symbol.
  set(missed "")
  foreach(sym IN LISTS EXPECT_VIOLATIONS)
    if(NOT sym IN_LIST offending_symbols)
      list(APPEND missed "${sym}")
    endif()
  endforeach()
  foreach(o IN LISTS offenders)
    message(STATUS "check_no_heap: (expected) offending reference ${o}")
  endforeach()
  if(missed)
    message("check_no_heap: negative control FAILED — not reported: ${missed}")
    message(FATAL_ERROR "check_no_heap: FAIL")
  endif()
  message(STATUS "check_no_heap: negative control OK — the check reports ${EXPECT_VIOLATIONS}")
  return()
endif()

if(offenders)
  list(LENGTH offenders n)
  foreach(o IN LISTS offenders)
    message("check_no_heap: offending reference ${o}")
  endforeach()
  message("check_no_heap: FAIL — ${n} heap/exception reference(s) in ${libname}")
  message(FATAL_ERROR "check_no_heap: FAIL")
endif()
message(STATUS "check_no_heap: PASS — ${libname} references no heap or exception symbol")
