# Checks that a written file is what its tool declares (`TOOL schema NAME`), for the CMake test
# scripts.

# expect_declared_header(TOOL NAME CSV OUT_NCOLS): CSV's header must be NAME's declared columns
# (`TOOL schema NAME`); sets OUT_NCOLS to their number.
function(expect_declared_header tool name csv out_ncols)
  execute_process(COMMAND ${tool} schema ${name} OUTPUT_VARIABLE schema RESULT_VARIABLE rc)
  string(REGEX MATCHALL "\n\\| `[^`]+`" declared "${schema}")
  string(REGEX REPLACE "\n\\| `([^`]+)`" "\\1" declared "${declared}")
  list(LENGTH declared ncols)
  string(REPLACE ";" "," declared "${declared}")
  file(STRINGS ${csv} lines LIMIT_COUNT 1)
  if(NOT rc EQUAL 0 OR NOT lines STREQUAL declared)
    message(FATAL_ERROR "${name} header '${lines}' is not the declared '${declared}'")
  endif()
  set(${out_ncols} ${ncols} PARENT_SCOPE)
endfunction()

# expect_as_declared(TOOL NAME FILE): FILE (a JSON or VTK file) must hold exactly NAME's
# declared keys or arrays (`TOOL schema NAME --check FILE` exits 0).
function(expect_as_declared tool name json)
  execute_process(COMMAND ${tool} schema ${name} --check ${json}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${json} is not as declared for ${name} (exit ${rc}):\n${out}${err}")
  endif()
endfunction()
