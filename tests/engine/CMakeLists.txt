didslam_add_test(test_delayed_init test_delayed_init.cpp)
target_link_libraries(test_delayed_init PRIVATE didslam::measurement_sim)
if(TARGET didslam_port_sim)
  # One ctest entry per case: rendering the synthetic camera is ~90 % of
  # their time, and under qemu-user a case takes minutes.
  add_executable(test_engine test_engine.cpp)
  target_link_libraries(test_engine PRIVATE didslam_test_main didslam::port_sim)
  didslam_add_test_cases(test_engine
    rail "rail sequence*"
    moving_object_0s "moving object from 0 s*"
    moving_object_4s "moving object from 4 s*"
    promotion_cap "DI-D promotions*"
    promotion_sigma "promotion_sigma_ratio*"
    promotion_track "promotion_track_px*"
    pose_clones "pose clones*"
    deterministic "the same input*"
    full_map "a full map*")
  # The determinism case runs on every target; the others are long under
  # qemu-user (didslam_add_test's LONG): 4-5 minutes for the rail.
  didslam_mark_long(test_engine_rail test_engine_moving_object_0s test_engine_moving_object_4s
                    test_engine_full_map test_engine_pose_clones)
  # The moving-object study measures the validators, not the target or its
  # memory safety (the other cases run the same code): in a slow build
  # (qemu-user, sanitizers; support/slow_build.hpp) it is left to host Release.
  # So does the pose clones' consistency study (four 450-frame sweeps); every
  # other engine case runs the clones too, as they are on by default.
  if(CMAKE_CROSSCOMPILING_EMULATOR OR DIDSLAM_SANITIZE)
    set_tests_properties(test_engine_moving_object_0s test_engine_moving_object_4s
                         test_engine_pose_clones PROPERTIES DISABLED TRUE)
  endif()
  # Lost and found (SPEC §8a), one ctest entry per case. The scenarios
  # measure recovery, the same code on every target: in a slow build only
  # the determinism case runs (its allocations: test_engine_no_heap).
  add_executable(test_relocalisation test_relocalisation.cpp)
  target_link_libraries(test_relocalisation PRIVATE didslam_test_main didslam::port_sim)
  didslam_add_test_cases(test_relocalisation
    cover "the lens covered*"
    blank "turned to a textureless wall*"
    frozen "frozen frames*"
    shake "a violent shake*"
    other_scene "a different scene*"
    deterministic "a loss and a recovery*")
  didslam_mark_long(test_relocalisation_deterministic)
  if(CMAKE_CROSSCOMPILING_EMULATOR OR DIDSLAM_SANITIZE)
    set_tests_properties(test_relocalisation_cover test_relocalisation_blank test_relocalisation_frozen
                         test_relocalisation_shake test_relocalisation_other_scene
                         PROPERTIES DISABLED TRUE)
  endif()
  didslam_add_test(test_engine_input LONG test_engine_input.cpp)
  target_link_libraries(test_engine_input PRIVATE didslam::port_sim)
  if(TARGET didslam_alloc_counter)
    didslam_add_test(test_engine_no_heap LONG test_engine_no_heap.cpp)
    target_link_libraries(test_engine_no_heap PRIVATE didslam::port_sim didslam_alloc_counter)
  endif()
endif()
didslam_add_test(test_feature_map test_feature_map.cpp)
didslam_add_test(test_relocalisation_map test_relocalisation_map.cpp)
didslam_add_test(test_metric_start test_metric_start.cpp)
