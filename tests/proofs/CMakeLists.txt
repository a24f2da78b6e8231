# Proofs of the fixed footprint (SPEC §11, STYLE 7).

# Link-level heap check, stack budget, header self-containment (+ controls).
include(${CMAKE_CURRENT_SOURCE_DIR}/static_checks.cmake)

# Run-time allocation counter: its control case.
if(TARGET didslam_alloc_counter)
  didslam_add_test(test_alloc_counter test_alloc_counter.cpp)
  target_link_libraries(test_alloc_counter PRIVATE didslam_alloc_counter)
endif()

# Install + find_package: a tiny consumer builds and runs against an installed
# copy of this build (host only: the consumer must run here).
if(NOT CMAKE_CROSSCOMPILING)
  set(_consumer_link_flags "")
  if(DIDSLAM_SANITIZE)
    set(_consumer_link_flags "-fsanitize=address,undefined")
  endif()
  add_test(NAME proof_install_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -DGENERATOR=${CMAKE_GENERATOR}
      -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DBUILD_TYPE=$<CONFIG>
      -DEXPECTED_MAX_FEATURES=${DIDSLAM_MAX_FEATURES}
      -DLINK_FLAGS=${_consumer_link_flags}
      -P ${PROJECT_SOURCE_DIR}/cmake/run_consumer_test.cmake)
  set_tests_properties(proof_install_consumer PROPERTIES TIMEOUT 300)
endif()
