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
# The file port (didslam::port_file) and the V4L2 port (didslam::port_v4l2),
# where this build has them. Their libraries are static, so a consumer links
# libpng, libjpeg and libv4l2 too: didslamConfig.cmake finds them again.
set(DIDSLAM_EXPORT_PNG OFF)
set(DIDSLAM_EXPORT_JPEG OFF)
set(DIDSLAM_EXPORT_V4L2 OFF)
foreach(port file v4l2)
  if(TARGET didslam_port_${port})
    install(TARGETS didslam_port_${port} EXPORT didslamTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/port/${port}/include/didslam
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
if(TARGET didslam_port_file AND DIDSLAM_FILE_HAS_PNG)
  set(DIDSLAM_EXPORT_PNG ON)
endif()
if(TARGET didslam_port_file AND DIDSLAM_FILE_HAS_JPEG)
  set(DIDSLAM_EXPORT_JPEG ON)
endif()
if(TARGET didslam_port_v4l2)
  set(DIDSLAM_EXPORT_V4L2 ON)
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
