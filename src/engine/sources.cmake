target_sources(didslam_core PRIVATE ${CMAKE_CURRENT_LIST_DIR}/engine.cpp)
