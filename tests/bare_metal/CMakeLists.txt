# Bare-metal (arm-none-eabi) proofs: nothing runs on the target, so only the
# checks that inspect build output are registered, plus the poison link.
include(${PROJECT_SOURCE_DIR}/tests/proofs/static_checks.cmake)

# ---- Poison link ----
# Every heap / exception entry point is wrapped (--wrap=sym makes each
# reference to sym a reference to __wrap_sym) and no __wrap_* exists, so any
# such reference from the core, or from the newlib-nano / libstdc++ code it
# pulls in, fails the link and the linker names it. --whole-archive links
# every object of the core, used or not; no --gc-sections.
set(_didslam_poison_symbols
  malloc free calloc realloc reallocarray memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  __cxa_throw __cxa_allocate_exception __cxa_rethrow)
foreach(sz j m)  # size_t mangles as j on 32-bit ARM; m listed for completeness
  foreach(kind w a)
    list(APPEND _didslam_poison_symbols
      _Zn${kind}${sz} _Zn${kind}${sz}RKSt9nothrow_t
      _Zn${kind}${sz}St11align_val_t _Zn${kind}${sz}St11align_val_tRKSt9nothrow_t)
  endforeach()
  foreach(kind l a)
    list(APPEND _didslam_poison_symbols
      _Zd${kind}Pv${sz} _Zd${kind}Pv${sz}St11align_val_t)
  endforeach()
endforeach()
foreach(kind l a)
  list(APPEND _didslam_poison_symbols
    _Zd${kind}Pv _Zd${kind}PvRKSt9nothrow_t _Zd${kind}PvSt11align_val_t
    _Zd${kind}PvSt11align_val_tRKSt9nothrow_t)
endforeach()
set(_didslam_wrap_options "")
foreach(sym IN LISTS _didslam_poison_symbols)
  list(APPEND _didslam_wrap_options "LINKER:--wrap=${sym}")
endforeach()

function(didslam_poison_link name library)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/poison_main.cpp)
  # newlib-nano comes from the toolchain file; nosys stubs the system calls.
  # The map file shows which object pulled in an offending symbol.
  target_link_options(${name} PRIVATE --specs=nosys.specs ${_didslam_wrap_options}
    "LINKER:-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map")
  target_link_libraries(${name} PRIVATE
    -Wl,--whole-archive $<TARGET_FILE:${library}> -Wl,--no-whole-archive)
  add_dependencies(${name} ${library})
endfunction()

# The proofs' names say the core they were built for (the toolchain file's
# DIDSLAM_CORE_NAME: cortex_m7, cortex_m4).
if(NOT DIDSLAM_CORE_NAME)
  set(DIDSLAM_CORE_NAME bare_metal)
endif()
didslam_poison_link(didslam_poison_link didslam_core)
list(LENGTH _didslam_poison_symbols _n)
find_program(DIDSLAM_SIZE NAMES ${CMAKE_CXX_COMPILER_TARGET}-size arm-none-eabi-size)
add_test(NAME proof_${DIDSLAM_CORE_NAME}_poison_link
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=didslam_poison_link
          -DMAP=${CMAKE_CURRENT_BINARY_DIR}/didslam_poison_link.map
          -DELF=$<TARGET_FILE:didslam_poison_link> -DSIZE=${DIDSLAM_SIZE}
          -P ${PROJECT_SOURCE_DIR}/cmake/check_poison_link.cmake)
# Both tests drive the build tool in this build tree: never at the same time.
set_tests_properties(proof_${DIDSLAM_CORE_NAME}_poison_link PROPERTIES RESOURCE_LOCK didslam_build_tree)
message(STATUS "didslam: ${DIDSLAM_CORE_NAME} poison link wraps ${_n} heap/exception symbols")

# Negative control: the same link over a library that mallocs, news and
# throws must fail, naming a wrapped symbol. Not part of `all`.
didslam_poison_link(didslam_poison_negative didslam_negative_heap)
set_target_properties(didslam_poison_negative PROPERTIES EXCLUDE_FROM_ALL ON)
add_test(NAME proof_${DIDSLAM_CORE_NAME}_poison_link_negative_control
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target didslam_poison_negative)
set_tests_properties(proof_${DIDSLAM_CORE_NAME}_poison_link_negative_control PROPERTIES
  PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_malloc'"
  RESOURCE_LOCK didslam_build_tree)
