# The CameraPort contract (include/didslam/camera_port.hpp), one table run
# over every port this build has: the synthetic camera and the firmware's
# frame buffer camera everywhere the tests build (host, ASan, armhf, arm64),
# the file port where it is built, and the V4L2 port on the fake device
# (tests/port_v4l2) where that is built (host, ASan, armhf with the staged
# libv4l2). The frame buffer camera is compiled from examples/firmware: it
# needs nothing but the core, so the host runs the same contract the
# firmware relies on.
didslam_add_test(test_port_camera_contract
  test_camera_contract.cpp
  ${PROJECT_SOURCE_DIR}/examples/firmware/frame_buffer_camera.cpp)
target_link_libraries(test_port_camera_contract PRIVATE didslam::port_sim)
target_include_directories(test_port_camera_contract PRIVATE ${PROJECT_SOURCE_DIR}/examples/firmware)

if(TARGET didslam_port_file)
  target_link_libraries(test_port_camera_contract PRIVATE didslam::port_file)
  target_include_directories(test_port_camera_contract PRIVATE ${PROJECT_SOURCE_DIR}/tests/port_file)
  # The file fixtures list and remove folders: readdir/stat on 32-bit ARM
  # need it. Only PGM frames are written, so no codec is needed.
  target_compile_definitions(test_port_camera_contract PRIVATE
    DIDSLAM_TEST_HAS_FILE=1 _FILE_OFFSET_BITS=64 DIDSLAM_TEST_HAS_PNG=0 DIDSLAM_TEST_HAS_JPEG=0)
else()
  target_compile_definitions(test_port_camera_contract PRIVATE DIDSLAM_TEST_HAS_FILE=0)
endif()

if(TARGET didslam_port_v4l2 AND TARGET didslam_fake_v4l2)
  target_link_libraries(test_port_camera_contract PRIVATE didslam::port_v4l2 didslam_fake_v4l2)
  target_compile_definitions(test_port_camera_contract PRIVATE DIDSLAM_TEST_HAS_V4L2=1)
else()
  target_compile_definitions(test_port_camera_contract PRIVATE DIDSLAM_TEST_HAS_V4L2=0)
endif()
