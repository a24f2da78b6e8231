# `didslam record` end to end: recordCommand(argc, argv) called in a test
# binary that links the fake V4L2 device (tests/port_v4l2), then the folder
# it wrote is checked pixel by pixel and, when this build has the file port,
# read back through it. Added from tests/port_v4l2, which defines the fake.
if(NOT TARGET didslam_fake_v4l2)
  return()
endif()
didslam_add_test(test_tool_record
  test_record_command.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/record_command.cpp
  ${PROJECT_SOURCE_DIR}/examples/tool/option_parser.cpp)
target_include_directories(test_tool_record PRIVATE ${PROJECT_SOURCE_DIR}/examples/tool)
target_link_libraries(test_tool_record PRIVATE didslam::port_v4l2 didslam_fake_v4l2)
if(TARGET didslam_port_file)
  target_link_libraries(test_tool_record PRIVATE didslam_port_file)
  target_compile_definitions(test_tool_record PRIVATE DIDSLAM_TEST_HAS_FILE_PORT=1)
endif()
