# Benchmarks: programs that print their figures, never tests (the machine is
# shared and noisy). bench_<name>.cpp becomes didslam_bench_<name>.
file(GLOB DIDSLAM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# The MRPT peer needs MRPT (below), so it is not one of the unconditional ones.
list(REMOVE_ITEM DIDSLAM_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_mrpt_peer.cpp)
foreach(src IN LISTS DIDSLAM_BENCH_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  string(REPLACE "bench_" "" name ${stem})
  add_executable(didslam_bench_${name} ${src})
  target_link_libraries(didslam_bench_${name} PRIVATE didslam::core didslam::measurement_sim didslam::port_sim)
  target_include_directories(didslam_bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endforeach()
# The recorded-problems benchmark reads the tool's association-problem format.
target_sources(didslam_bench_recorded_problems PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool/association_problem.cpp)
target_include_directories(didslam_bench_recorded_problems PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Issue 14's timing peer: MRPT's JCBB (Debian: libmrpt-slam-dev), only where
# MRPT's slam module is installed; without it the other benchmarks still build.
find_package(mrpt-slam QUIET)
if(TARGET mrpt::slam)
  add_executable(didslam_bench_mrpt_peer bench_mrpt_peer.cpp)
  target_link_libraries(didslam_bench_mrpt_peer PRIVATE didslam::core mrpt::slam)
  message(STATUS "didslam: MRPT ${mrpt-slam_VERSION} found, building didslam_bench_mrpt_peer")
else()
  message(STATUS "didslam: mrpt-slam not found, the MRPT peer benchmark (didslam_bench_mrpt_peer) is skipped")
endif()
