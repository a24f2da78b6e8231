# Tool-side code of `didslam` (examples/tool): trajectory evaluation, the
# --config format, run.png, the scenario filter (--cover/--freeze/--blank),
# and `didslam run` end to end (outputs, bad usage, an interrupted run, the
# scenarios, and the real checkerboard sequence when its data is here).
didslam_add_test(test_trajectory_metrics test_trajectory_metrics.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/trajectory_metrics.cpp)
didslam_add_test(test_engine_config test_engine_config.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/engine_config.cpp)
didslam_add_test(test_run_plot test_run_plot.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/run_plot.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/plot_raster.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/png_writer.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/trajectory_metrics.cpp)
didslam_add_test(test_frame_disturbance test_frame_disturbance.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/frame_disturbance.cpp)
foreach(t test_trajectory_metrics test_engine_config test_run_plot test_frame_disturbance)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool)
endforeach()

if(DIDSLAM_BUILD_EXAMPLES)
  find_program(DIDSLAM_BASH bash REQUIRED)
  add_test(NAME test_run_command
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_command_test.sh
      $<TARGET_FILE:didslam> "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set_tests_properties(test_run_command PROPERTIES TIMEOUT 900)
  didslam_mark_long(test_run_command)

  # The real sequences (not in the repository; skipped when absent), with the
  # library defaults. Host Release only: under an emulator or a sanitizer they
  # take minutes and measure nothing new (the engine tests cover those builds).
  # Bounds, from docs/results.md ("Real video"): the checkerboard measures
  # 0.25 % (a lost track: 20-35 %); EuRoC 1.85 %, 1.7-2.0 % under nine
  # perturbed process noises (HOHCT 5.9-10.3 %, a lost track tens of %): the
  # 3 % bound keeps that gain, short of the real-video issue's 1 % target.
  # tum_fr1_rpy has no ATE test: with its readout the defaults still lose
  # the track at frame ~81, without it the orientation drifts (docs/results.md).
  set(DIDSLAM_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
      "folder holding the real test data (vamr_checkerboard/, euroc_v1_01/)")
  if(NOT CMAKE_CROSSCOMPILING AND NOT DIDSLAM_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
    foreach(seq_bound_frames IN ITEMS "vamr_checkerboard;1.0;700" "euroc_v1_01;3.0;85")
      list(GET seq_bound_frames 0 seq)
      list(GET seq_bound_frames 1 bound)
      list(GET seq_bound_frames 2 min_frames)
      add_test(NAME test_run_${seq}
        COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_real_sequence_test.sh
          $<TARGET_FILE:didslam> ${DIDSLAM_DATA_DIR}/${seq} ${bound} ${min_frames})
      set_tests_properties(test_run_${seq} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
    endforeach()
    # No silent wrong pose: every pose reported tracked (not a "# lost" line)
    # within a bound of the ground truth, no alignment. Measured (docs/
    # results.md, "Real video"): checkerboard 0.009 m, EuRoC 0.034 m, TUM
    # with its 0.03 s readout 0.092 m over the 81 frames it keeps. TUM
    # without its readout, a rolling-shutter camera run as a global one,
    # was lost at frame ~41 (0.083 m until then); with the fast-motion
    # policies it is tracked to the end while its orientation drifts by up
    # to 14 deg, 0.11-0.28 m off at the end as the rounding of one change
    # or another falls: 0.3 m (41 % of its path) still fails the run-away
    # this test is for (carried on past the turn-away, TUM's pose once ran
    # 0.77 m off while reported ok).
    foreach(honest IN ITEMS "vamr_checkerboard;0.05;" "euroc_v1_01;0.08;" "tum_fr1_rpy;0.3;"
                            "tum_fr1_rpy;0.1;0.03")
      list(GET honest 0 seq)
      list(GET honest 1 bound)
      list(GET honest 2 readout)
      set(suffix "")
      if(readout)
        set(suffix "_readout")
      endif()
      add_test(NAME test_run_${seq}_tracked_poses${suffix}
        COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_real_honest_test.sh
          $<TARGET_FILE:didslam> ${DIDSLAM_DATA_DIR}/${seq} ${bound} ${readout})
      set_tests_properties(test_run_${seq}_tracked_poses${suffix} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
    endforeach()
    # The lens covered for 1 s and for 5 s in the middle of each sequence
    # (EuRoC's 4.5 s: 1 s and 2 s), SPEC §8a: never tracked "ok" while
    # covered, lost frames left out of trajectory.tum, ATE over the frames
    # not lost within 1.5x of the uncovered run (a wrong relocalisation
    # fails it). The checkerboard must come back within 45 frames of a 1 s
    # cover (it measures 42 since reference points are kept through
    # rejections, 24 before, while after its 5 s cover it came back 22
    # frames after the image, 76 before: which RANSAC attempt succeeds on
    # its look-alike corners is luck; issue 13's target is 5); after its 5 s
    # cover, and on EuRoC and TUM, the
    # engine does not come back soon or at all yet (docs/results.md,
    # "Relocalisation"), so there that is printed, not asserted.
    foreach(cover IN ITEMS "vamr_checkerboard;353;30;relocalised;45" "vamr_checkerboard;293;150;any;0"
                           "euroc_v1_01;35;20;any;0" "euroc_v1_01;25;40;any;0"
                           "tum_fr1_rpy;105;30;any;0" "tum_fr1_rpy;45;150;any;0")
      list(GET cover 0 seq)
      list(GET cover 1 start)
      list(GET cover 2 frames)
      list(GET cover 3 want)
      list(GET cover 4 within)
      add_test(NAME test_run_${seq}_cover_${frames}
        COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_real_cover_test.sh
          $<TARGET_FILE:didslam> ${DIDSLAM_DATA_DIR}/${seq} ${start} ${frames} 1.5 ${want} ${within})
      set_tests_properties(test_run_${seq}_cover_${frames} PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
    endforeach()
  endif()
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

# The marker start (`didslam run --marker` and `--board`, issue 13) on the
# synthetic rail and a dataset of its frames: the host builds only (a few
# 300-frame runs; the detectors themselves are tested on every target by
# test_port_sim).
# The real checkerboard's checks (two 736-frame runs) in host Release only.
if(DIDSLAM_BUILD_EXAMPLES AND TARGET make_synthetic_dataset AND NOT CMAKE_CROSSCOMPILING)
  set(marker_test_data "")
  if(NOT DIDSLAM_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
    set(marker_test_data ${DIDSLAM_DATA_DIR})
  endif()
  add_test(NAME test_run_marker
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_marker_test.sh
      $<TARGET_FILE:didslam> $<TARGET_FILE:make_synthetic_dataset> "${marker_test_data}")
  set_tests_properties(test_run_marker PROPERTIES TIMEOUT 900)
endif()

# Scenarios that break tracking (--cover, --freeze, --blank, --shake), on the
# synthetic rail and, with the file port, --cover on a dataset.
if(DIDSLAM_BUILD_EXAMPLES)
  set(scenario_dataset_maker "")
  if(TARGET make_synthetic_dataset)
    set(scenario_dataset_maker $<TARGET_FILE:make_synthetic_dataset>)
  endif()
  add_test(NAME test_run_scenarios
    COMMAND ${DIDSLAM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/run_scenarios_test.sh
      $<TARGET_FILE:didslam> "${scenario_dataset_maker}" "${CMAKE_CROSSCOMPILING_EMULATOR}")
  set_tests_properties(test_run_scenarios PROPERTIES TIMEOUT 900)
  didslam_mark_long(test_run_scenarios)
endif()

# House rule (issue 11): no function in examples/ over 80 lines. A static
# check of the sources, run once (host builds); skipped (exit 2) without
# Universal Ctags.
if(NOT CMAKE_CROSSCOMPILING AND NOT DIDSLAM_SANITIZE)
  add_test(NAME check_example_function_lengths
    COMMAND ${DIDSLAM_BASH} ${PROJECT_SOURCE_DIR}/examples/scripts/function_lengths.sh --max 80 --top 3)
  set_tests_properties(check_example_function_lengths PROPERTIES SKIP_RETURN_CODE 2)
endif()
