# The proofs that need no target binary to run (SPEC §11, STYLE 7, 16): they
# inspect build output with CMake scripts on the host, so they are registered
# in every build — host, Linux ARM and bare-metal Cortex-M alike. Included
# from tests/proofs/CMakeLists.txt (hosted) and tests/bare_metal/CMakeLists.txt.
set(_didslam_proofs_dir ${PROJECT_SOURCE_DIR}/tests/proofs)

# ---- Link level: the core's objects reference no heap and no exceptions ----
add_test(NAME proof_core_no_heap
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:didslam_core>
          -P ${PROJECT_SOURCE_DIR}/cmake/check_no_heap.cmake)

# Negative control: the same script over a library that calls malloc, new and
# throw must report each of them (the script checks that it did).
add_library(didslam_negative_heap STATIC ${_didslam_proofs_dir}/negative/heap_user.cpp)
if(CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(_size_t_code m)
else()
  set(_size_t_code j)
endif()
set(_expected_heap_symbols
  malloc calloc realloc free __cxa_allocate_exception __cxa_throw
  _Znw${_size_t_code} _Zna${_size_t_code} _Znw${_size_t_code}St11align_val_t _ZdlPv${_size_t_code})
string(REPLACE ";" "," _expected_heap_symbols "${_expected_heap_symbols}")
add_test(NAME proof_no_heap_negative_control
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:didslam_negative_heap>
          "-DEXPECT_VIOLATIONS=${_expected_heap_symbols}"
          -P ${PROJECT_SOURCE_DIR}/cmake/check_no_heap.cmake)

# ---- Stack budget from -fstack-usage (GCC only) ----
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The budget is of the real builds: ASan puts redzones around every stack
  # object and inflates frames (PnP's EPnP start: 26.8 KB under ASan, ~5.5 KB
  # in Release), so a sanitizer build does not check it.
  if(NOT DIDSLAM_SANITIZE)
    add_test(NAME proof_core_stack_budget
      COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<TARGET_OBJECTS:didslam_core>" -DLIMIT=16384
              -P ${PROJECT_SOURCE_DIR}/cmake/check_stack_usage.cmake)
  endif()

  add_library(didslam_negative_stack OBJECT ${_didslam_proofs_dir}/negative/stack_hog.cpp)
  target_compile_options(didslam_negative_stack PRIVATE -O2 -fstack-usage)
  add_test(NAME proof_stack_negative_control
    COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<TARGET_OBJECTS:didslam_negative_stack>" -DLIMIT=16384
            -DEXPECT_VIOLATIONS=bigFrame,unboundedFrame
            -P ${PROJECT_SOURCE_DIR}/cmake/check_stack_usage.cmake)
endif()

# ---- Every public header compiles on its own ----
# One generated translation unit per header, each including only that
# header, compiled with the core's strict flags as part of `all`: a header
# that misses an include breaks the build.
file(GLOB _didslam_public_headers CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/include/didslam/*.hpp)
list(APPEND _didslam_public_headers ${PROJECT_BINARY_DIR}/include/didslam/build_config.hpp)
set(_header_tus "")
foreach(header IN LISTS _didslam_public_headers)
  get_filename_component(name "${header}" NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${name}.cpp)
  file(CONFIGURE OUTPUT ${tu}
    CONTENT "// Generated: <didslam/${name}.hpp> must compile on its own.\n#include <didslam/${name}.hpp>\n")
  list(APPEND _header_tus ${tu})
endforeach()
add_library(didslam_header_check OBJECT ${_header_tus})
target_link_libraries(didslam_header_check PRIVATE didslam::core)
target_compile_options(didslam_header_check PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Werror -fno-exceptions -fno-rtti)
