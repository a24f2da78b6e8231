# Image front-end tests (SPEC §4, §7): patches, ZNCC, active search,
# candidate tracking, corners; images are made procedurally in each test.
didslam_add_test(test_patch_zncc test_patch_zncc.cpp)
didslam_add_test(test_patch_source test_patch_source.cpp)
didslam_add_test(test_active_search test_active_search.cpp)
didslam_add_test(test_candidate_tracker test_candidate_tracker.cpp)
didslam_add_test(test_corner_detector test_corner_detector.cpp)
didslam_add_test(test_detection_cells test_detection_cells.cpp)
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_frontend_noalloc test_frontend_noalloc.cpp)
  target_link_libraries(test_frontend_noalloc PRIVATE didslam_alloc_counter)
endif()
