target_sources(didslam_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/engine.cpp
  ${CMAKE_CURRENT_LIST_DIR}/engine_params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/feature_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_result.cpp
  ${CMAKE_CURRENT_LIST_DIR}/metric_start.cpp
  ${CMAKE_CURRENT_LIST_DIR}/relocalisation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/relocalisation_map.cpp)
