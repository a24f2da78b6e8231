didslam_add_test(test_delayed_init test_delayed_init.cpp)
target_link_libraries(test_delayed_init PRIVATE didslam::measurement_sim)
if(TARGET didslam_port_sim)
  didslam_add_test(test_engine test_engine.cpp)
  target_link_libraries(test_engine PRIVATE didslam::port_sim)
  # Eight 300-frame runs of the synthetic camera: about 1-2 min on the host,
  # but under qemu-user (armhf) on the shared 2-core machine it passed the
  # default 900 s (measured: killed at 900 s with the machine's load at 5).
  set_tests_properties(test_engine PROPERTIES TIMEOUT 2400)
  didslam_add_test(test_engine_input test_engine_input.cpp)
  target_link_libraries(test_engine_input PRIVATE didslam::port_sim)
  if(TARGET didslam_alloc_counter)
    didslam_add_test(test_engine_no_heap test_engine_no_heap.cpp)
    target_link_libraries(test_engine_no_heap PRIVATE didslam::port_sim didslam_alloc_counter)
  endif()
endif()
