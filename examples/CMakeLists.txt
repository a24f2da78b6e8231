# Examples, tools and benchmarks (top level only).
add_subdirectory(tool)
if(DIDSLAM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
