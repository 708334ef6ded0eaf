# Runs the reduced wear suite with its gates; fails on a non-zero exit or a missing report.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TOOL} wear --suite validation/wear_suite_ci.toml
                        --gates validation/wear_gates_ci.toml --out ${OUT} --jobs 2 --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "msdm-validate wear: exit code ${rc}\n${out}${err}")
endif()
foreach(f summary.md summary.json claims.csv junit.xml)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "wear report: ${f} missing")
  endif()
endforeach()
file(READ ${OUT}/summary.md md)
foreach(claim ch5_rank ch5_d2_max ch5_sand_hardness ch3_rank load_sharing)
  string(FIND "${md}" "${claim}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "wear report does not mention ${claim}")
  endif()
endforeach()
# The README's verdict table is generated from this report (msdm-validate summary), never typed:
# it must be exactly what the tool prints for the report just written.
execute_process(COMMAND ${TOOL} summary ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE table
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "msdm-validate summary: exit code ${rc}\n${err}")
endif()
file(READ README.md readme)
string(FIND "${readme}" "<!-- wear-verdicts:begin -->\n" begin)
string(FIND "${readme}" "<!-- wear-verdicts:end -->" end)
if(begin EQUAL -1 OR end EQUAL -1)
  message(FATAL_ERROR "README.md has no <!-- wear-verdicts:begin/end --> block")
endif()
math(EXPR begin "${begin} + 29")
math(EXPR len "${end} - ${begin}")
string(SUBSTRING "${readme}" ${begin} ${len} shown)
if(NOT shown STREQUAL table)
  message(FATAL_ERROR "README.md's wear verdict table differs from the report ${OUT}: "
                      "regenerate it with `build/validation/msdm-validate summary ${OUT}` and "
                      "paste the output between the markers.\nREADME:\n${shown}\nreport:\n${table}")
endif()
