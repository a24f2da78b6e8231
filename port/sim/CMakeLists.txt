# didslam::measurement_sim — the measurement-level simulation (known 3-D
# points, a 6-DoF trajectory drawn from the motion model, noisy pixels). Header
# only, no heap, no files: it runs wherever the core runs.
add_library(didslam_measurement_sim INTERFACE)
add_library(didslam::measurement_sim ALIAS didslam_measurement_sim)
target_include_directories(didslam_measurement_sim INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(didslam_measurement_sim INTERFACE didslam_core)
set_target_properties(didslam_measurement_sim PROPERTIES EXPORT_NAME measurement_sim)
