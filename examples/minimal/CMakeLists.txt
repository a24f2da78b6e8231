# An application using an installed didslam:
#   cmake -S examples/minimal -B build-minimal -DCMAKE_PREFIX_PATH=<didslam prefix>
# CI builds and runs it this way in the proof_install_consumer test
# (tests/consumer adds this folder).
cmake_minimum_required(VERSION 3.20)
project(didslam_minimal LANGUAGES CXX)

find_package(didslam REQUIRED)

add_executable(didslam_minimal main.cpp)
target_compile_features(didslam_minimal PRIVATE cxx_std_17)
target_link_libraries(didslam_minimal PRIVATE didslam::core)
