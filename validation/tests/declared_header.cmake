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
