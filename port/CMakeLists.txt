# Ports: what feeds the core from outside. Each port is its own target in its
# own folder. The synthetic camera builds everywhere (it runs on a
# microcontroller too); the file and V4L2 ports need a hosted Linux.
add_subdirectory(sim)
if(NOT DIDSLAM_BARE_METAL)
  foreach(port file v4l2)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${port}/CMakeLists.txt)
      add_subdirectory(${port})
    endif()
  endforeach()
endif()
