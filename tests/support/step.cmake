# step(<command> [<arg>...]) for the scripts the tests run with cmake -P: runs the command, prints
# its output, and leaves its standard output in step_output; stops the script, with the command
# and all it printed, when it fails.
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}${err}")
  endif()
  message("${out}")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()
