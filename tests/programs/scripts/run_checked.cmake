# run(<command> [args...]): runs the command; a non-zero exit is a FATAL_ERROR that shows the
# command, its stdout and its stderr; on success OUT holds its stdout.  Included by the
# program-test scripts that need every step to succeed (cmake -P).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()
