# Tests of the synthetic camera (didslam::port_sim): scene, renderer,
# trajectories, the CameraPort contract, and its footprint proofs.
didslam_add_test(test_port_sim LONG
  test_scene.cpp
  test_render.cpp
  test_trajectory.cpp
  test_synthetic_camera.cpp
  test_square_marker.cpp
  test_checkerboard_marker.cpp)
target_link_libraries(test_port_sim PRIVATE didslam::port_sim)

if(TARGET didslam_alloc_counter)
  didslam_add_test(test_port_sim_no_heap LONG test_port_sim_no_heap.cpp)
  target_link_libraries(test_port_sim_no_heap PRIVATE didslam::port_sim didslam_alloc_counter)
endif()

# Link level: the port's objects reference no heap and no exceptions, as the
# core's (SPEC §11) — it must link into firmware with the poison link too.
add_test(NAME proof_port_sim_no_heap
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:didslam_port_sim>
          -P ${PROJECT_SOURCE_DIR}/cmake/check_no_heap.cmake)

# Stack budget of the port's functions, as the core's (-fstack-usage).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME proof_port_sim_stack_budget
    COMMAND ${CMAKE_COMMAND} "-DOBJECTS=$<TARGET_OBJECTS:didslam_port_sim>" -DLIMIT=16384
            -P ${PROJECT_SOURCE_DIR}/cmake/check_stack_usage.cmake)
endif()
