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
