# didslam::core — the filter mathematics and validation. Eigen only: no I/O,
# no heap, no exceptions, no RTTI (SPEC §11).
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_config.hpp.in
               ${PROJECT_BINARY_DIR}/include/didslam/build_config.hpp @ONLY)

add_library(didslam_core STATIC
  status.cpp
  camera_port.cpp
  sinks.cpp
  rotation.cpp
  camera_model.cpp
  inverse_depth.cpp
  motion_model.cpp
  measurement_model.cpp
  rolling_shutter.cpp
  dense.cpp
  filter.cpp
  delayed_init.cpp
  candidate_store.cpp
  detection_cells.cpp
  noise_adaptation.cpp
)
# Each module folder (validation/, frontend/, …) lists its own sources in a
# sources.cmake of target_sources(didslam_core PRIVATE …).
file(GLOB DIDSLAM_MODULE_SOURCE_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/sources.cmake)
foreach(list IN LISTS DIDSLAM_MODULE_SOURCE_LISTS)
  include(${list})
endforeach()

add_library(didslam::core ALIAS didslam_core)
set_target_properties(didslam_core PROPERTIES OUTPUT_NAME didslam_core EXPORT_NAME core)
target_include_directories(didslam_core
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:include>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(didslam_core PUBLIC Eigen3::Eigen)
target_compile_features(didslam_core PUBLIC cxx_std_17)
target_compile_options(didslam_core PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
  -fno-exceptions -fno-rtti
  $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
# Bare metal: every function and object in a section of its own, so that a
# firmware linked with --gc-sections keeps only what it calls of the core
# (not, say, the double-precision instantiations a float engine never
# reaches: 4 KB of a Cortex-M4 image).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  target_compile_options(didslam_core PRIVATE -ffunction-sections -fdata-sections)
endif()
# Eigen must never reach for the heap on its own; the core also must not pull
# in Eigen's iostream support.
target_compile_definitions(didslam_core PRIVATE EIGEN_NO_IO)
