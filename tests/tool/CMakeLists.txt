# Tool-side code of `didslam` (examples/tool): trajectory evaluation, the
# --config format, and `didslam run` end to end (outputs, bad usage, an
# interrupted run, and the real checkerboard sequence when its data is here).
didslam_add_test(test_trajectory_metrics test_trajectory_metrics.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/trajectory_metrics.cpp)
didslam_add_test(test_engine_config test_engine_config.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/engine_config.cpp)
foreach(t test_trajectory_metrics test_engine_config)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool)
endforeach()
