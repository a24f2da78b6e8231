# A downstream project that uses an installed didslam through find_package.
# Built by the proof_install_consumer test against a fresh `cmake --install`.
cmake_minimum_required(VERSION 3.20)
project(didslam_consumer LANGUAGES CXX)

find_package(didslam REQUIRED)

add_executable(didslam_consumer main.cpp)
target_link_libraries(didslam_consumer PRIVATE didslam::core)
# The capacity the test expects the installed build to report.
target_compile_definitions(didslam_consumer PRIVATE
  EXPECTED_MAX_FEATURES=${EXPECTED_MAX_FEATURES})

# The README's embedding example, built the way a user builds it.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../examples/minimal minimal)

# The ports, where the installed build has them.
if(TARGET didslam::port_file OR TARGET didslam::port_v4l2)
  add_executable(didslam_consumer_ports ports.cpp)
  target_compile_features(didslam_consumer_ports PRIVATE cxx_std_17)
  foreach(port file v4l2)
    if(TARGET didslam::port_${port})
      string(TOUPPER ${port} upper)
      target_link_libraries(didslam_consumer_ports PRIVATE didslam::port_${port})
      target_compile_definitions(didslam_consumer_ports PRIVATE DIDSLAM_CONSUMER_HAS_${upper}=1)
    endif()
  endforeach()
endif()
