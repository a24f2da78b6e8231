# Tests of didslam::port_v4l2 against a user-space fake V4L2 device beneath
# the real libv4l2 (fake_v4l2_device.hpp). The fake lives here only; it is
# never part of the port library.
if(NOT TARGET didslam_port_v4l2)
  return()
endif()
find_package(Threads REQUIRED)

# The fake: an object library, so that its syscall() is always linked in, and
# exported so that libv4l2 and libv4lconvert bind to it instead of libc's.
add_library(didslam_fake_v4l2 OBJECT fake_v4l2_device.cpp)
target_include_directories(didslam_fake_v4l2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(didslam_fake_v4l2 PUBLIC cxx_std_17)
target_compile_options(didslam_fake_v4l2 PRIVATE -Wall -Wextra)
target_link_libraries(didslam_fake_v4l2 PUBLIC ${CMAKE_DL_LIBS} Threads::Threads)
target_link_options(didslam_fake_v4l2 INTERFACE "LINKER:--export-dynamic-symbol=syscall")

didslam_add_test(test_port_v4l2
  test_v4l2_formats.cpp
  test_v4l2_faults.cpp
  test_v4l2_helpers.cpp)
# libv4l2 directly too: the fault tests quiet its log (v4l2_log_file).
target_link_libraries(test_port_v4l2 PRIVATE didslam::port_v4l2 didslam_fake_v4l2 Threads::Threads PkgConfig::V4L2)
# The helpers' tests reach the port's private headers.
target_include_directories(test_port_v4l2 PRIVATE ${PROJECT_SOURCE_DIR}/port/v4l2/src)

if(TARGET didslam_alloc_counter)
  didslam_add_test(test_port_v4l2_no_heap test_v4l2_no_heap.cpp)
  target_link_libraries(test_port_v4l2_no_heap PRIVATE didslam::port_v4l2 didslam_fake_v4l2 didslam_alloc_counter)
endif()

# `didslam record` end to end through the fake (its own folder, added from
# here because it needs the fake).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../tool_record/CMakeLists.txt)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../tool_record ${CMAKE_CURRENT_BINARY_DIR}/../tool_record)
endif()

# The fake is never part of the port library (link-level check).
add_test(NAME proof_port_v4l2_no_fake
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DLIBRARY=$<TARGET_FILE:didslam_port_v4l2>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fake.cmake)
