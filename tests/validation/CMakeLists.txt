# Validation tests (SPEC §5): chi-square gates, HOHCT against brute force,
# JCBB against HOHCT, 1-point RANSAC against both, budgets, no allocation,
# the problem format and tool.
didslam_add_test(test_chi_square test_chi_square.cpp)
didslam_add_test(test_hohct LONG test_hohct.cpp)
didslam_add_test(test_jcbb LONG test_jcbb.cpp)
didslam_add_test(test_onepoint_ransac LONG test_onepoint_ransac.cpp)
didslam_add_test(test_validation_budgets test_validation_budgets.cpp)
# Zero allocations, by the run-time counter (absent in sanitizer builds).
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_validation_noalloc LONG test_validation_noalloc.cpp)
  target_link_libraries(test_validation_noalloc PRIVATE didslam_alloc_counter)
endif()

# The association-problem format: the parser lives with the tool (it uses the
# standard library); its test compiles that source.
didslam_add_test(test_association_problem test_association_problem.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/association_problem.cpp)
target_include_directories(test_association_problem PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool)

# `didslam validate` end to end against golden output (the tool is built with
# the examples).
if(DIDSLAM_BUILD_EXAMPLES)
  add_test(NAME test_validate_command
    COMMAND ${CMAKE_COMMAND}
      -DTOOL=$<TARGET_FILE:didslam>
      "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}"
      -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/data/mixed_problems.txt
      -DEXPECTED_STDOUT=${CMAKE_CURRENT_SOURCE_DIR}/data/mixed_problems.expected_stdout
      -DEXPECTED_STDERR=${CMAKE_CURRENT_SOURCE_DIR}/data/mixed_problems.expected_stderr
      -DEXPECTED_STATUS=2
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_validate_golden.cmake)
endif()
