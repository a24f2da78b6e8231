# didslam::port_v4l2 — a live camera through libv4l2 behind the CameraPort
# contract (SPEC §12). Linux only; built when libv4l2 is found.
#
# A cross build finds libv4l2 only in a sysroot holding the target's
# libv4l-dev, libv4l-0, libv4lconvert0 and libjpeg (Debian's armhf packages
# unpacked with dpkg -x, as .ci/stage-v4l2-armhf does): pass it as
# DIDSLAM_V4L2_SYSROOT. Without one the port is skipped, because the host's
# pkg-config would otherwise hand the cross compiler the host's x86-64 library.
set(DIDSLAM_V4L2_SYSROOT "" CACHE PATH
    "cross builds: a folder holding the target's libv4l2 (usr/include, usr/lib/<triple>)")

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(STATUS "didslam::port_v4l2 skipped: V4L2 is Linux only")
  return()
endif()
if(CMAKE_CROSSCOMPILING AND NOT DIDSLAM_V4L2_SYSROOT)
  message(STATUS "didslam::port_v4l2 skipped: cross build without DIDSLAM_V4L2_SYSROOT "
                 "(a folder with the target's libv4l2; see .ci/stage-v4l2-armhf)")
  return()
endif()

find_package(PkgConfig QUIET)
if(NOT PKG_CONFIG_FOUND)
  message(STATUS "didslam::port_v4l2 skipped: pkg-config not found")
  return()
endif()

set(DIDSLAM_V4L2_LIBDIR "")
if(DIDSLAM_V4L2_SYSROOT)
  # pkg-config reads only the sysroot's .pc files and prefixes their paths with
  # it; find_library (behind IMPORTED_TARGET) may then look inside it.
  file(GLOB DIDSLAM_V4L2_PC "${DIDSLAM_V4L2_SYSROOT}/usr/lib/*/pkgconfig/libv4l2.pc")
  if(NOT DIDSLAM_V4L2_PC)
    message(STATUS "didslam::port_v4l2 skipped: no usr/lib/*/pkgconfig/libv4l2.pc under "
                   "DIDSLAM_V4L2_SYSROOT=${DIDSLAM_V4L2_SYSROOT}")
    return()
  endif()
  list(GET DIDSLAM_V4L2_PC 0 DIDSLAM_V4L2_PC)
  get_filename_component(DIDSLAM_V4L2_PCDIR "${DIDSLAM_V4L2_PC}" DIRECTORY)
  get_filename_component(DIDSLAM_V4L2_LIBDIR "${DIDSLAM_V4L2_PCDIR}" DIRECTORY)
  set(ENV{PKG_CONFIG_LIBDIR} "${DIDSLAM_V4L2_PCDIR}")
  set(ENV{PKG_CONFIG_SYSROOT_DIR} "${DIDSLAM_V4L2_SYSROOT}")
  list(APPEND CMAKE_FIND_ROOT_PATH "${DIDSLAM_V4L2_SYSROOT}")
endif()

pkg_check_modules(V4L2 QUIET IMPORTED_TARGET GLOBAL libv4l2)
if(NOT V4L2_FOUND)
  message(STATUS "didslam::port_v4l2 skipped: libv4l2 not found by pkg-config "
                 "(Debian: apt-get install libv4l-dev)")
  return()
endif()
message(STATUS "didslam::port_v4l2: libv4l2 ${V4L2_VERSION} ${V4L2_LINK_LIBRARIES}")

didslam_add_port(v4l2
  src/v4l2_camera.cpp
  src/device_error.cpp
  src/grey_conversion.cpp
)
target_link_libraries(didslam_port_v4l2 PRIVATE PkgConfig::V4L2)
target_compile_options(didslam_port_v4l2 PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
  -fno-exceptions -fno-rtti)
if(DIDSLAM_V4L2_LIBDIR)
  # libv4l2.so needs libv4lconvert.so.0 and libjpeg.so.62 from the same
  # folder; the linker must be told where to look for them.
  target_link_options(didslam_port_v4l2 INTERFACE "LINKER:-rpath-link,${DIDSLAM_V4L2_LIBDIR}")
  # At run time (under qemu-user, whose -L names only the cross libc) every
  # binary that links the port finds them through the build RPATH CMake
  # gives it (the library's folder; rewritten on install). It must be
  # DT_RPATH, not DT_RUNPATH: only RPATH also serves libv4l2's own
  # dependencies (libv4lconvert, libjpeg).
  target_link_options(didslam_port_v4l2 INTERFACE "LINKER:--disable-new-dtags")
endif()
