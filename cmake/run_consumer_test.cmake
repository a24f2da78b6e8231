# Install the current build into a scratch prefix, then configure, build and
# run tests/consumer and examples/minimal against it with find_package(didslam). Invoked by the
# proof_install_consumer ctest:
#   cmake -DBUILD_DIR=… -DSOURCE_DIR=… -DWORK_DIR=… -DGENERATOR=… -DCXX_COMPILER=…
#         -DBUILD_TYPE=… -DEXPECTED_MAX_FEATURES=… [-DLINK_FLAGS=…] -P run_consumer_test.cmake
cmake_minimum_required(VERSION 3.20)

include(${CMAKE_CURRENT_LIST_DIR}/script_args.cmake)
didslam_require_vars(run_consumer_test BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER EXPECTED_MAX_FEATURES)

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run_consumer_test: ${step} failed (${rc})")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
  message(STATUS "run_consumer_test: ${step}: ok")
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/didslam/config.hpp include/didslam/build_config.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "run_consumer_test: ${f} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE private_headers ${prefix}/include/didslam/dense.hpp)
if(private_headers)
  message(FATAL_ERROR "run_consumer_test: private header installed: ${private_headers}")
endif()

set(configure_args -S ${SOURCE_DIR} -B ${consumer_build} -G ${GENERATOR}
  -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix}
  -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DEXPECTED_MAX_FEATURES=${EXPECTED_MAX_FEATURES})
if(DEFINED LINK_FLAGS AND NOT LINK_FLAGS STREQUAL "")
  list(APPEND configure_args "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
endif()
run("configure consumer" ${CMAKE_COMMAND} ${configure_args})
run("build consumer" ${CMAKE_COMMAND} --build ${consumer_build})
run("run consumer" ${consumer_build}/didslam_consumer)
if(NOT last_output MATCHES "didslam consumer: OK")
  message(FATAL_ERROR "run_consumer_test: the consumer did not report OK")
endif()
run("run minimal example" ${consumer_build}/minimal/didslam_minimal)
if(NOT last_output MATCHES "didslam minimal: OK")
  message(FATAL_ERROR "run_consumer_test: examples/minimal did not report OK")
endif()
# The ports, when this build installed any.
if(EXISTS ${consumer_build}/didslam_consumer_ports)
  run("run ports consumer" ${consumer_build}/didslam_consumer_ports)
  if(NOT last_output MATCHES "didslam consumer ports: OK")
    message(FATAL_ERROR "run_consumer_test: the ports consumer did not report OK")
  endif()
endif()
message(STATUS "run_consumer_test: PASS — find_package(didslam) consumer built and ran against ${prefix}")
