# Tool-side code of `didslam` (examples/tool): trajectory evaluation, the
# --config format, run.png, and `didslam run` end to end (outputs, bad usage, an
# interrupted run, and the real checkerboard sequence when its data is here).
didslam_add_test(test_trajectory_metrics test_trajectory_metrics.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/trajectory_metrics.cpp)
didslam_add_test(test_engine_config test_engine_config.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/engine_config.cpp)
didslam_add_test(test_run_plot test_run_plot.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/run_plot.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/plot_raster.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/png_writer.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/trajectory_metrics.cpp)
foreach(t test_trajectory_metrics test_engine_config test_run_plot)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool)
endforeach()

if(DIDSLAM_BUILD_EXAMPLES)
  find_program(DIDSLAM_BASH bash REQUIRED)
  add_test(NAME test_run_command
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_command_test.sh
      $<TARGET_FILE:didslam> "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set_tests_properties(test_run_command PROPERTIES TIMEOUT 900)
  didslam_mark_long(test_run_command)

  # The real sequence (not in the repository; skipped when absent).
  set(DIDSLAM_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
      "folder holding the real test data (vamr_checkerboard/)")
  add_test(NAME test_run_vamr_checkerboard
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_vamr_test.sh
      $<TARGET_FILE:didslam> ${DIDSLAM_DATA_DIR}/vamr_checkerboard
      "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set_tests_properties(test_run_vamr_checkerboard PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The dataset path of `didslam run` against the in-memory synthetic sequence,
# and damaged frames in a dataset (needs the file port in the tool).
if(DIDSLAM_BUILD_EXAMPLES AND TARGET didslam_port_file)
  add_executable(make_synthetic_dataset make_synthetic_dataset.cpp)
  target_link_libraries(make_synthetic_dataset PRIVATE didslam::port_sim)
  add_test(NAME test_run_dataset
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_dataset_test.sh
      $<TARGET_FILE:didslam> $<TARGET_FILE:make_synthetic_dataset> "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set_tests_properties(test_run_dataset PROPERTIES TIMEOUT 900)
  didslam_mark_long(test_run_dataset)
endif()

# House rule (issue 11): no function in examples/ over 80 lines. A static
# check of the sources, run once (host builds); skipped (exit 2) without
# Universal Ctags.
if(NOT CMAKE_CROSSCOMPILING AND NOT DIDSLAM_SANITIZE)
  add_test(NAME check_example_function_lengths
    COMMAND ${DIDSLAM_BASH} ${PROJECT_SOURCE_DIR}/examples/scripts/function_lengths.sh --max 80 --top 3)
  set_tests_properties(check_example_function_lengths PROPERTIES SKIP_RETURN_CODE 2)
endif()
