# Negative control: builds a target that must FAIL to link, and passes only if
# it did and the linker named every expected undefined symbol.
#
#   cmake -DBUILD_DIR=<dir> -DTARGET=<target> "-DEXPECT=<sym;sym;...>" -P check_link_fails.cmake
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/script_args.cmake)
didslam_require_vars(check_link_fails BUILD_DIR TARGET EXPECT)

didslam_build_target(${BUILD_DIR} ${TARGET} rc out)
if(rc EQUAL 0)
  message(FATAL_ERROR "check_link_fails: FAIL — ${TARGET} linked; the heap stub let an allocation through")
endif()
# A compile error would also fail the build: insist on the link's own words.
set(missing "")
foreach(sym IN LISTS EXPECT)
  if(out MATCHES "undefined reference to `${sym}'")
    message(STATUS "check_link_fails: rejected: ${sym}")
  else()
    list(APPEND missing ${sym})
  endif()
endforeach()
if(missing)
  message("${out}")
  message(FATAL_ERROR "check_link_fails: FAIL — the failed build did not name: ${missing}")
endif()
list(LENGTH EXPECT n)
message(STATUS "check_link_fails: PASS — ${TARGET} fails to link, naming all ${n} allocation entry points")
