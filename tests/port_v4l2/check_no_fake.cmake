# cmake -DNM=<nm> -DLIBRARY=<libdidslam_port_v4l2.a> -P check_no_fake.cmake
# The fake device lives in tests only: the port library must neither define
# syscall() nor contain any of the fake's symbols, and must reach the device
# through libv4l2 (v4l2_open, v4l2_ioctl) rather than raw ioctl().
execute_process(COMMAND ${NM} --defined-only ${LIBRARY} OUTPUT_VARIABLE defined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_no_fake: ${NM} failed on ${LIBRARY}")
endif()
if(defined MATCHES "[ \t][TtWw] syscall\n" OR defined MATCHES "FakeV4l2Device")
  message(FATAL_ERROR "check_no_fake: FAIL: ${LIBRARY} defines syscall() or the fake device")
endif()
execute_process(COMMAND ${NM} --undefined-only ${LIBRARY} OUTPUT_VARIABLE undefined)
if(NOT undefined MATCHES "v4l2_open" OR NOT undefined MATCHES "v4l2_ioctl")
  message(FATAL_ERROR "check_no_fake: FAIL: ${LIBRARY} does not call v4l2_open/v4l2_ioctl")
endif()
message(STATUS "check_no_fake: PASS: ${LIBRARY} holds no fake and goes through libv4l2")
