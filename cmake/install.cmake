# cmake --install produces a package that find_package(didslam) consumes.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS didslam_core EXPORT didslamTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/didslam
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/didslam/build_config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/didslam)
# The synthetic camera (didslam::port_sim) and its headers.
if(TARGET didslam_port_sim)
  install(TARGETS didslam_port_sim EXPORT didslamTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/port/sim/include/didslam
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT didslamTargets NAMESPACE didslam::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/didslam)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/didslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/didslamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/didslam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/didslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/didslamConfig.cmake
              ${PROJECT_BINARY_DIR}/didslamConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/didslam)
