# Batch validation (SPEC §5): HOHCT, JCBB, 1-point RANSAC, individual compatibility, none,
# chi-square gates. Included by src/CMakeLists.txt.
target_sources(didslam_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/chi_square.cpp
  ${CMAKE_CURRENT_LIST_DIR}/joint_distance.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hohct.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jcbb.cpp
  ${CMAKE_CURRENT_LIST_DIR}/onepoint_ransac.cpp
  ${CMAKE_CURRENT_LIST_DIR}/individual_compatibility.cpp
  ${CMAKE_CURRENT_LIST_DIR}/no_validation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/batch_validator.cpp
)
