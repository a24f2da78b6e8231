# Metric start's PnP (SPEC §9): accuracy on seeded scenes, the reprojection
# Jacobian, every failure status, the real board data, no allocation.
didslam_add_test(test_pnp
  test_pnp_accuracy.cpp
  test_pnp_failures.cpp
  test_pose_refinement.cpp)

# The real data (not in the repository): four board corners of frame 1 of
# vamr_checkerboard against its ground truth. The test skips, with a
# message, when the folder is absent.
set(DIDSLAM_VAMR_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/vamr_checkerboard"
    CACHE PATH "vamr_checkerboard test data (skipped when absent)")
didslam_add_test(test_pnp_vamr test_pnp_vamr.cpp)
target_compile_definitions(test_pnp_vamr PRIVATE
  DIDSLAM_VAMR_DATA_DIR="${DIDSLAM_VAMR_DATA_DIR}")

# Zero allocations, by the run-time counter (absent in sanitizer builds).
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_pnp_noalloc test_pnp_noalloc.cpp)
  target_link_libraries(test_pnp_noalloc PRIVATE didslam_alloc_counter)
endif()
