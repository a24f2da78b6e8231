# Ports: what feeds the core from outside. Each port is its own target in its
# own folder. The synthetic camera builds everywhere (it runs on a
# microcontroller too); the file and V4L2 ports need a hosted Linux, and each
# can be switched off (-DDIDSLAM_PORT_FILE=OFF, -DDIDSLAM_PORT_V4L2=OFF), e.g.
# for a board that has a camera but no use for datasets.
option(DIDSLAM_PORT_FILE "build didslam::port_file (hosted builds)" ON)
option(DIDSLAM_PORT_V4L2 "build didslam::port_v4l2 (Linux builds with libv4l2)" ON)

# didslam_add_port(<name> <source>...): the static library didslam_port_<name>
# and its alias didslam::port_<name>, public headers in the port's include/
# (installed under include/), private ones in its src/, linked to the core.
# Each port adds its own compile options and libraries.
function(didslam_add_port name)
  set(target didslam_port_${name})
  add_library(${target} STATIC ${ARGN})
  add_library(didslam::port_${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${target} EXPORT_NAME port_${name})
  target_include_directories(${target}
    PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:include>
    PRIVATE
      ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC didslam_core)
endfunction()

add_subdirectory(sim)
if(NOT DIDSLAM_BARE_METAL)
  foreach(port file v4l2)
    string(TOUPPER ${port} port_upper)
    if(DIDSLAM_PORT_${port_upper} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${port}/CMakeLists.txt)
      add_subdirectory(${port})
    endif()
  endforeach()
endif()
