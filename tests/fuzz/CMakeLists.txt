# libFuzzer targets for every file parser of issue 5: images (each decoder),
# the dataset indexes (TUM list, EuRoC csv, sensor.yaml, times file, TUM and
# EuRoC trajectories), calibration, reference points, and the tool's engine
# config and association-problem parsers.
#
# A project of its own, built with clang only (libFuzzer comes with it):
#     CC=clang CXX=clang++ cmake -S tests/fuzz -B /work/file-fuzz -G Ninja
# It adds the library's tree as a subfolder with everything instrumented
# (-fsanitize=fuzzer-no-link,address,undefined) and builds only what the
# fuzzers link. .ci/stage-fuzz builds and runs them.
cmake_minimum_required(VERSION 3.20)
project(didslam_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzzers need clang (libFuzzer): CC=clang CXX=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The library is built -fno-rtti: UBSan's vptr check cannot work there.
set(DIDSLAM_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
add_compile_options(-fsanitize=fuzzer-no-link ${DIDSLAM_FUZZ_SANITIZERS})
add_link_options(${DIDSLAM_FUZZ_SANITIZERS})

set(DIDSLAM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_subdirectory(${DIDSLAM_ROOT} didslam EXCLUDE_FROM_ALL)
if(NOT TARGET didslam_port_file)
  message(FATAL_ERROR "didslam::port_file is missing: nothing to fuzz")
endif()

# The parsers need almost nothing of the core: its headers (and generated
# build_config.hpp), plus, for the tool's config parser, toString of the
# validation method, which drags in the validators and the dense Cholesky.
# Building the whole core with clang + ASan would triple this stage's time,
# so the fuzzers link a copy of the port and of those few core files instead
# (the link names any file missing here if the core is reorganised).
get_target_property(_port_dir didslam_port_file SOURCE_DIR)
get_target_property(_port_sources didslam_port_file SOURCES)
get_target_property(_port_defs didslam_port_file COMPILE_DEFINITIONS)
list(TRANSFORM _port_sources PREPEND ${_port_dir}/)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
file(GLOB _validation_sources ${DIDSLAM_ROOT}/src/validation/*.cpp)
add_library(fuzz_parsers STATIC ${_port_sources} ${_validation_sources}
  ${DIDSLAM_ROOT}/src/dense.cpp ${DIDSLAM_ROOT}/src/sinks.cpp ${DIDSLAM_ROOT}/src/status.cpp)
target_include_directories(fuzz_parsers PUBLIC
  $<TARGET_PROPERTY:didslam_port_file,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:didslam_core,INTERFACE_INCLUDE_DIRECTORIES>
  PRIVATE ${_port_dir}/src ${DIDSLAM_ROOT}/src)
target_link_libraries(fuzz_parsers PUBLIC Eigen3::Eigen)
if(_port_defs)
  target_compile_definitions(fuzz_parsers PRIVATE ${_port_defs})
endif()
if(DIDSLAM_FILE_HAS_PNG)
  find_package(PNG REQUIRED)
  target_link_libraries(fuzz_parsers PUBLIC PNG::PNG)
endif()
if(DIDSLAM_FILE_HAS_JPEG)
  find_package(JPEG REQUIRED)
  target_link_libraries(fuzz_parsers PUBLIC JPEG::JPEG)
endif()

# didslam_add_fuzzer(<name> <sources…>)
function(didslam_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fuzz_parsers)
  target_include_directories(${name} PRIVATE ${DIDSLAM_ROOT}/examples/tool ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY DIDSLAM_FUZZERS ${name})
endfunction()

didslam_add_fuzzer(fuzz_image fuzz_image.cpp)
didslam_add_fuzzer(fuzz_dataset_index fuzz_dataset_index.cpp)
didslam_add_fuzzer(fuzz_calibration fuzz_calibration.cpp)
didslam_add_fuzzer(fuzz_reference_points fuzz_reference_points.cpp)

# The tool's parsers, compiled straight from examples/tool (they are not a
# library). Left out, with a message, while they are not in the tree.
set(_tool ${DIDSLAM_ROOT}/examples/tool)
if(EXISTS ${_tool}/engine_config.cpp AND EXISTS ${_tool}/engine_config.hpp)
  didslam_add_fuzzer(fuzz_engine_config fuzz_engine_config.cpp ${_tool}/engine_config.cpp)
else()
  message(STATUS "didslam fuzz: examples/tool/engine_config.cpp absent, fuzz_engine_config skipped")
endif()
if(EXISTS ${_tool}/association_problem.cpp AND EXISTS ${_tool}/association_problem.hpp)
  didslam_add_fuzzer(fuzz_association_problem fuzz_association_problem.cpp ${_tool}/association_problem.cpp)
else()
  message(STATUS "didslam fuzz: examples/tool/association_problem.cpp absent, fuzz_association_problem skipped")
endif()

# The seed corpus is generated, not committed: fuzz_make_seeds writes small
# inputs for each fuzzer (images through libpng / libjpeg when found).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE fuzz_parsers)
target_include_directories(fuzz_make_seeds PRIVATE ${_tool})
if(TARGET fuzz_engine_config AND TARGET fuzz_association_problem)
  target_sources(fuzz_make_seeds PRIVATE ${_tool}/engine_config.cpp ${_tool}/association_problem.cpp)
  target_compile_definitions(fuzz_make_seeds PRIVATE DIDSLAM_SEEDS_HAVE_TOOL=1)
endif()
if(DIDSLAM_FILE_HAS_PNG)
  target_compile_definitions(fuzz_make_seeds PRIVATE DIDSLAM_TEST_HAS_PNG=1)
endif()
if(DIDSLAM_FILE_HAS_JPEG)
  target_compile_definitions(fuzz_make_seeds PRIVATE DIDSLAM_TEST_HAS_JPEG=1)
endif()

get_property(_fuzzers GLOBAL PROPERTY DIDSLAM_FUZZERS)
add_custom_target(fuzzers DEPENDS ${_fuzzers} fuzz_make_seeds)
# The list the CI stage runs, one name a line.
string(REPLACE ";" "\n" _list "${_fuzzers}")
file(WRITE ${CMAKE_BINARY_DIR}/fuzzers.txt "${_list}\n")
