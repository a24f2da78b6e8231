# Proofs of the fixed footprint (SPEC §11, STYLE 7).

# Link-level heap check, stack budget, header self-containment (+ controls).
include(${CMAKE_CURRENT_SOURCE_DIR}/static_checks.cmake)

# Run-time allocation counter: its control case.
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_alloc_counter test_alloc_counter.cpp)
  target_link_libraries(test_alloc_counter PRIVATE didslam_alloc_counter)
endif()
