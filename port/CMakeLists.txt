# Ports: what feeds the core from outside. Each port is its own target in its
# own folder. The synthetic camera builds everywhere (it runs on a
# microcontroller too); the file and V4L2 ports need a hosted Linux, and each
# can be switched off (-DDIDSLAM_PORT_FILE=OFF, -DDIDSLAM_PORT_V4L2=OFF), e.g.
# for a board that has a camera but no use for datasets.
option(DIDSLAM_PORT_FILE "build didslam::port_file (hosted builds)" ON)
option(DIDSLAM_PORT_V4L2 "build didslam::port_v4l2 (Linux builds with libv4l2)" ON)
add_subdirectory(sim)
if(NOT DIDSLAM_BARE_METAL)
  foreach(port file v4l2)
    string(TOUPPER ${port} port_upper)
    if(DIDSLAM_PORT_${port_upper} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${port}/CMakeLists.txt)
      add_subdirectory(${port})
    endif()
  endforeach()
endif()
