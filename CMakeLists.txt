cmake_minimum_required(VERSION 3.20)
project(didslam VERSION 0.1.0 LANGUAGES CXX)

# ---- Capacities (SPEC §11): compile-time, reaching the code only through the
# generated header <didslam/build_config.hpp>, so a consumer of an installed
# copy compiles against exactly the capacities the library was built with.
set(DIDSLAM_MAX_FEATURES 32 CACHE STRING "N_max: features in the EKF state")
set(DIDSLAM_MAX_PAIRS 64 CACHE STRING "M_max: matched pairs one validation call takes")
set(DIDSLAM_MAX_CANDIDATES 32 CACHE STRING "DI-D candidates tracked at once")
set(DIDSLAM_MAX_RELOC_POINTS 32 CACHE STRING "world points the relocalisation map keeps")
set(DIDSLAM_MAX_IMAGE_WIDTH 752 CACHE STRING "largest frame width, pixels")
set(DIDSLAM_MAX_IMAGE_HEIGHT 480 CACHE STRING "largest frame height, pixels")
set(DIDSLAM_PATCH_SIZE 11 CACHE STRING "odd patch side P, pixels (3 to 31)")
set(DIDSLAM_DEFAULT_SCALAR float CACHE STRING "scalar of didslam::Config: float or double")
set_property(CACHE DIDSLAM_DEFAULT_SCALAR PROPERTY STRINGS float double)
option(DIDSLAM_ROLLED_PATCHES "each feature keeps the neighbourhood its patch is resampled from once the camera rolls (~370 B a feature)" ON)
option(DIDSLAM_FAST_MOTION "the policies for fast real motion: detection and promotion by the image motion field, the widened search and the process noise that adapts (~4 KB of flash)" ON)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(DIDSLAM_TOP_LEVEL ON)
else()
  set(DIDSLAM_TOP_LEVEL OFF)
endif()
option(DIDSLAM_BUILD_TESTS "build the tests (top level only)" ${DIDSLAM_TOP_LEVEL})
option(DIDSLAM_BUILD_EXAMPLES "build the examples and benchmarks (top level only)" ${DIDSLAM_TOP_LEVEL})
# The benchmarks only print figures; CI compiles them in the host Release
# build and leaves them out of the sanitizer and cross builds, which never
# run them.
option(DIDSLAM_BUILD_BENCHMARKS "with the examples, build the benchmarks" ON)
option(DIDSLAM_SANITIZE "build everything with ASan + UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Bare-metal targets (arm-none-eabi) have no hosted ports, tests or tools.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(DIDSLAM_BARE_METAL ON)
else()
  set(DIDSLAM_BARE_METAL OFF)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(DIDSLAM_SANITIZE)
  # UBSan's vptr check needs RTTI, which the core and ports are built without
  # (-fno-rtti): a test that uses a polymorphic port type then fails to link.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(port)

if(DIDSLAM_TOP_LEVEL AND DIDSLAM_BUILD_TESTS AND NOT DIDSLAM_BARE_METAL)
  enable_testing()
  add_subdirectory(tests)
endif()
# Bare metal still registers the proofs that need no target binary to run
# (link-level heap check, stack budget, headers, poison link).
if(DIDSLAM_TOP_LEVEL AND DIDSLAM_BUILD_TESTS AND DIDSLAM_BARE_METAL)
  enable_testing()
  add_subdirectory(tests/bare_metal)
endif()
if(DIDSLAM_TOP_LEVEL AND DIDSLAM_BUILD_EXAMPLES AND NOT DIDSLAM_BARE_METAL)
  add_subdirectory(examples)
endif()
# On bare metal the only example is the firmware (its tests run it in qemu).
if(DIDSLAM_TOP_LEVEL AND DIDSLAM_BUILD_EXAMPLES AND DIDSLAM_BARE_METAL)
  add_subdirectory(examples/firmware)
endif()

include(cmake/install.cmake)
