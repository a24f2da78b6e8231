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
