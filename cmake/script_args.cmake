# What the `cmake -P` check scripts share: their required -D variables and
# building one target of a build tree, output and errors together.

# didslam_require_vars(<script> <var>...): a fatal error naming the first
# variable that is unset or empty.
function(didslam_require_vars script)
  foreach(var IN LISTS ARGN)
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
      message(FATAL_ERROR "${script}: ${var} is not set")
    endif()
  endforeach()
endfunction()

# didslam_build_target(<build dir> <target> <rc var> <output var>): runs
# `cmake --build <dir> --target <target>`; sets <rc var> to its exit code and
# <output var> to its stdout followed by its stderr.
function(didslam_build_target dir target rc_var out_var)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${dir} --target ${target}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${rc_var} ${rc} PARENT_SCOPE)
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

# didslam_run_timed(<command> <timeout s> <rc var> <out var> <err var>
#                   <seconds var>): runs <command> (a list) once with the
# timeout; sets its exit status, stdout, stderr and the wall seconds it took.
function(didslam_run_timed command timeout rc_var out_var err_var seconds_var)
  string(TIMESTAMP t0 "%s")
  execute_process(COMMAND ${command} TIMEOUT ${timeout}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s")
  math(EXPR seconds "${t1} - ${t0}")
  set(${rc_var} "${rc}" PARENT_SCOPE)
  set(${out_var} "${out}" PARENT_SCOPE)
  set(${err_var} "${err}" PARENT_SCOPE)
  set(${seconds_var} ${seconds} PARENT_SCOPE)
endfunction()
