# didslam::port_file — recorded sequences (SPEC §12): PGM natively, PNG through
# libpng, JPEG through libjpeg, the TUM / EuRoC / plain-folder layouts, and
# the calibration, reference-point and trajectory files. Hosted Linux only
# (POSIX file calls); it allocates (strings, index vectors) and may throw
# std::bad_alloc, unlike the core.
#
# libpng and libjpeg are optional: where they are not found (the armhf and
# arm64 sysroots have neither) the port still builds with PGM alone, and a
# PNG or JPEG frame is kUnsupportedFormat with a message saying so
# (imageFormatAvailable() tells the caller in advance).
find_package(PNG QUIET)
find_package(JPEG QUIET)

didslam_add_port(file
  src/calibration_file.cpp
  src/dataset.cpp
  src/euroc_ground_truth.cpp
  src/euroc_sensor_yaml.cpp
  src/file_sequence.cpp
  src/frame_lists.cpp
  src/image_decoder.cpp
  src/jpeg_decoder.cpp
  src/natural_order.cpp
  src/pgm_decoder.cpp
  src/png_decoder.cpp
  src/read_file.cpp
  src/reference_points_file.cpp
  src/text_fields.cpp
  src/tum_trajectory.cpp
)
target_compile_options(didslam_port_file PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
# 64-bit inode numbers and sizes on 32-bit targets too: without it readdir()
# and stat() fail with EOVERFLOW on armhf (seen under qemu on this host's
# file system). Private: no public header exposes off_t or struct stat.
target_compile_definitions(didslam_port_file PRIVATE _FILE_OFFSET_BITS=64)

set(DIDSLAM_FILE_CODECS "PGM")
if(PNG_FOUND)
  target_link_libraries(didslam_port_file PRIVATE PNG::PNG)
  target_compile_definitions(didslam_port_file PRIVATE DIDSLAM_FILE_HAS_PNG=1)
  string(APPEND DIDSLAM_FILE_CODECS " PNG")
endif()
if(JPEG_FOUND)
  target_link_libraries(didslam_port_file PRIVATE JPEG::JPEG)
  target_compile_definitions(didslam_port_file PRIVATE DIDSLAM_FILE_HAS_JPEG=1)
  string(APPEND DIDSLAM_FILE_CODECS " JPEG")
endif()
# For the tests: which codecs this build has.
set(DIDSLAM_FILE_HAS_PNG ${PNG_FOUND} CACHE INTERNAL "port_file decodes PNG")
set(DIDSLAM_FILE_HAS_JPEG ${JPEG_FOUND} CACHE INTERNAL "port_file decodes JPEG")
if(NOT PNG_FOUND OR NOT JPEG_FOUND)
  message(STATUS "didslam port_file: decodes ${DIDSLAM_FILE_CODECS} only (libpng/libjpeg not found for this "
                 "target); other images are reported as kUnsupportedFormat")
else()
  message(STATUS "didslam port_file: decodes ${DIDSLAM_FILE_CODECS}")
endif()
