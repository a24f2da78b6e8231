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

# didslam::port_sim — the synthetic camera: a ray-cast textured room along
# known trajectories, behind the CameraPort contract (SPEC §12). Built with
# the core's discipline (no heap, no exceptions, no RTTI, no files): it runs
# on a microcontroller too.
didslam_add_port(sim
  src/scene.cpp
  src/trajectory.cpp
  src/render.cpp
  src/synthetic_camera.cpp
)
target_compile_options(didslam_port_sim PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
  -fno-exceptions -fno-rtti
  $<$<CXX_COMPILER_ID:GNU>:-fstack-usage>)
target_compile_definitions(didslam_port_sim PRIVATE EIGEN_NO_IO)
