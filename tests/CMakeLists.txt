# Tests: doctest binaries run by ctest (one ctest entry per binary). Cross
# builds run them through CMAKE_CROSSCOMPILING_EMULATOR (qemu-user).
find_package(doctest REQUIRED)

add_library(didslam_test_main STATIC test_main.cpp)
target_link_libraries(didslam_test_main PUBLIC doctest::doctest didslam::core)
# Tests may reach the core's private headers (they mirror src/).
target_include_directories(didslam_test_main PUBLIC
  ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(didslam_test_main PUBLIC -Wall -Wextra)
# didslam's toString(Status) is found by ADL inside doctest's stringifier and
# returns a const char*; double stringification turns it into doctest's String.
target_compile_definitions(didslam_test_main PUBLIC DOCTEST_CONFIG_DOUBLE_STRINGIFY)

# didslam_add_test(<name> <sources…>): a doctest binary registered with ctest.
function(didslam_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE didslam_test_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900)
endfunction()

# didslam_alloc_counter: link it into a test binary to count every heap
# allocation (tests/support/alloc_counter.hpp). It replaces the allocator, as
# ASan does, so it does not exist in sanitizer builds: guard its use with
# if(TARGET didslam_alloc_counter).
if(NOT DIDSLAM_SANITIZE)
  add_library(didslam_alloc_counter OBJECT support/alloc_counter.cpp)
  target_include_directories(didslam_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(didslam_alloc_counter PUBLIC cxx_std_17)
  target_compile_options(didslam_alloc_counter PRIVATE -Wall -Wextra -fno-builtin)
endif()

add_subdirectory(core)
# One folder per area of src/ (plus proofs/); each has its own CMakeLists.txt.
# A port's tests exist only where the port was built (port/CMakeLists.txt).
foreach(area validation proofs frontend pnp sim engine port_file port_v4l2 tool)
  if(area MATCHES "^port_(file|v4l2)$" AND NOT TARGET didslam_${area})
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
