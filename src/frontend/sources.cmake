# Image front end (SPEC §4, §7): patches, ZNCC, active search, candidate
# tracking, Shi–Tomasi corners over a grid, the start marker. Included by
# src/CMakeLists.txt.
target_sources(didslam_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/patch.cpp
  ${CMAKE_CURRENT_LIST_DIR}/patch_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/zncc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/region_scan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/peak_refinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/active_search.cpp
  ${CMAKE_CURRENT_LIST_DIR}/candidate_tracker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/corner_detector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/quad_scan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/square_marker.cpp
  ${CMAKE_CURRENT_LIST_DIR}/checkerboard_marker.cpp
)
# The detector's score loop takes a square root per pixel of a sum of squares
# (never negative): without errno to set, the compiler vectorises it.
set_property(SOURCE ${CMAKE_CURRENT_LIST_DIR}/corner_detector.cpp APPEND PROPERTY COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-fno-math-errno>)
