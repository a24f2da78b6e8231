# Validation tests (SPEC §5): chi-square gates, HOHCT against brute force,
# JCBB against HOHCT, budgets, no allocation, the problem format and tool.
didslam_add_test(test_chi_square test_chi_square.cpp)
didslam_add_test(test_hohct test_hohct.cpp)
didslam_add_test(test_jcbb test_jcbb.cpp)
didslam_add_test(test_validation_budgets test_validation_budgets.cpp)
# Zero allocations, by the run-time counter (absent in sanitizer builds).
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_validation_noalloc test_validation_noalloc.cpp)
  target_link_libraries(test_validation_noalloc PRIVATE didslam_alloc_counter)
endif()
