# Helpers shared by the tool tests (included by cli_*.cmake).

# Runs a command and fails the test, with its output, unless it exits 0.
function(run_ok)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}: exit code ${rc}\n${out}${err}")
  endif()
endfunction()
