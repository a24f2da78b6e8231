# Runs `didslam validate --method all` on a problem file and compares its
# output with the golden files: stdout with time_us masked, stderr with the
# file path masked, and the exit status.
#   cmake -DTOOL=... -DINPUT=... -DEXPECTED_STDOUT=... -DEXPECTED_STDERR=...
#         -DEXPECTED_STATUS=2 -P run_validate_golden.cmake
# EMULATOR: the cross build's CMAKE_CROSSCOMPILING_EMULATOR (qemu), empty on
# the host; a script test is not run through it by ctest, so it is named here.
execute_process(COMMAND ${EMULATOR} ${TOOL} validate --method all ${INPUT}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX REPLACE "time_us=[0-9.]+" "time_us=T" out "${out}")
string(REPLACE "${INPUT}" "FILE" err "${err}")
string(REGEX REPLACE "M_max = [0-9]+" "M_max = N" err "${err}")  # any capacity build
file(READ ${EXPECTED_STDOUT} want_out)
file(READ ${EXPECTED_STDERR} want_err)
if(NOT status EQUAL EXPECTED_STATUS)
  message(FATAL_ERROR "exit status ${status}, expected ${EXPECTED_STATUS}\n${err}")
endif()
if(NOT out STREQUAL want_out)
  message(FATAL_ERROR "stdout differs from ${EXPECTED_STDOUT}:\n${out}")
endif()
if(NOT err STREQUAL want_err)
  message(FATAL_ERROR "stderr differs from ${EXPECTED_STDERR}:\n${err}")
endif()
message(STATUS "didslam validate output matches the golden files")
