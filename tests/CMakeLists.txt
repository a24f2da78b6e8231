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
# Under an emulator (qemu-user: ~30x slower, float in software) or with the
# sanitizers the Monte-Carlo tests run fewer trials (support/slow_build.hpp).
if(CMAKE_CROSSCOMPILING_EMULATOR)
  target_compile_definitions(didslam_test_main PUBLIC DIDSLAM_TEST_UNDER_EMULATOR=1)
else()
  target_compile_definitions(didslam_test_main PUBLIC DIDSLAM_TEST_UNDER_EMULATOR=0)
endif()
if(DIDSLAM_SANITIZE)
  target_compile_definitions(didslam_test_main PUBLIC DIDSLAM_TEST_SANITIZED=1)
else()
  target_compile_definitions(didslam_test_main PUBLIC DIDSLAM_TEST_SANITIZED=0)
endif()

# didslam_add_test(<name> [LONG] <sources…>): a doctest binary registered
# with ctest. LONG: the test takes minutes under qemu-user (a long synthetic
# sequence or a Monte-Carlo study); it gets the ctest label `long` and a
# COST that makes ctest -j start it first. `.ci/test` runs the long tests on
# the host builds and armhf, and leaves them out on arm64 (ctest -LE long),
# which would double the CI's emulated time.
function(didslam_add_test name)
  set(long OFF)
  if(ARGV1 STREQUAL "LONG")
    list(POP_FRONT ARGN)
    set(long ON)
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE didslam_test_main)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900)
  if(long)
    didslam_mark_long(${name})
  endif()
endfunction()

# didslam_mark_long(<test>…): the `long` label and COST of didslam_add_test's
# LONG, for tests registered with add_test (same directory only).
function(didslam_mark_long)
  set_tests_properties(${ARGN} PROPERTIES LABELS long COST 500)
endfunction()

# didslam_add_test_cases(<binary> <suffix> <doctest case pattern> [<suffix> <pattern>]…):
# one ctest entry <binary>_<suffix> per group of the binary's test cases, so
# ctest -j runs a long binary's cases in parallel, plus <binary>_rest for any
# case no pattern names (it passes with no case). COST puts them first.
function(didslam_add_test_cases binary)
  set(patterns "")
  while(ARGN)
    list(POP_FRONT ARGN suffix pattern)
    add_test(NAME ${binary}_${suffix} COMMAND ${binary} "--test-case=${pattern}")
    set_tests_properties(${binary}_${suffix} PROPERTIES TIMEOUT 900 COST 1000)
    list(APPEND patterns "${pattern}")
  endwhile()
  list(JOIN patterns "," excluded)
  add_test(NAME ${binary}_rest COMMAND ${binary} "--test-case-exclude=${excluded}")
  set_tests_properties(${binary}_rest PROPERTIES TIMEOUT 900)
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
# A port's tests exist only where the port was built (port/CMakeLists.txt);
# port/ (the contract of all ports) comes after them, as it uses the V4L2 fake.
foreach(area validation proofs frontend pnp sim engine port_file port_v4l2 port tool)
  if(area MATCHES "^port_(file|v4l2)$" AND NOT TARGET didslam_${area})
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
