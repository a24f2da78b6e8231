# The `didslam` command-line tool: one main dispatching to subcommands, each
# subcommand in its own <name>_command.cpp. Subcommands that need a port which
# this build lacks (no libv4l2, no libpng/libjpeg on a cross target) are left
# out, and main.cpp leaves out their rows (DIDSLAM_TOOL_HAS_*).
file(GLOB DIDSLAM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET didslam_port_v4l2)
  list(FILTER DIDSLAM_TOOL_SOURCES EXCLUDE REGEX "/record_command\\.cpp$")
endif()
if(DIDSLAM_TOOL_SOURCES)
  add_executable(didslam ${DIDSLAM_TOOL_SOURCES})
  target_link_libraries(didslam PRIVATE didslam::core didslam::measurement_sim didslam::port_sim)
  target_include_directories(didslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(TARGET didslam_port_file)
    target_link_libraries(didslam PRIVATE didslam_port_file)
    target_compile_definitions(didslam PRIVATE DIDSLAM_TOOL_HAS_FILE=1)
  endif()
  if(TARGET didslam_port_v4l2)
    target_link_libraries(didslam PRIVATE didslam_port_v4l2)
    target_compile_definitions(didslam PRIVATE DIDSLAM_TOOL_HAS_V4L2=1)
  endif()
  install(TARGETS didslam RUNTIME DESTINATION bin)
endif()
