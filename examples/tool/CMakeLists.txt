# The `didslam` command-line tool: one main dispatching to subcommands, each
# subcommand in its own <name>_command.cpp.
file(GLOB DIDSLAM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DIDSLAM_TOOL_SOURCES)
  add_executable(didslam ${DIDSLAM_TOOL_SOURCES})
  target_link_libraries(didslam PRIVATE didslam::core didslam::measurement_sim didslam::port_sim)
  target_include_directories(didslam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  install(TARGETS didslam RUNTIME DESTINATION bin)
endif()
