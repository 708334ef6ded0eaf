# msdm-validate's exit codes: 1 when a regression gate fails (and the report is still written),
# 2 on bad input (and nothing is written).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(WRITE ${OUT}/strict.toml "[[gate]]
name = \"impossible\"
metric = \"pressed_sand.verification.window.rel_l2\"
kind = \"regression\"
better = \"lower\"
baseline = 0.0
tolerance = 0.001
why = \"a gate no lattice can pass, to see the run fail\"
")
execute_process(COMMAND ${TOOL} compare ${SRC}/cases/pressed_sand.toml --constants lattice
                --gates ${OUT}/strict.toml --out ${OUT}/fail --no-figures --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT EXISTS ${OUT}/fail/junit.xml)
  message(FATAL_ERROR "failing gate: exit ${rc}\n${out}${err}")
endif()
file(READ ${OUT}/fail/junit.xml junit)
if(NOT junit MATCHES "failures=\"1\"")
  message(FATAL_ERROR "junit.xml does not record the failure:\n${junit}")
endif()
file(WRITE ${OUT}/bad.toml "[[gate]]\nname = \"x\"\n")
execute_process(COMMAND ${TOOL} compare ${SRC}/cases/pressed_sand.toml --gates ${OUT}/bad.toml
                --out ${OUT}/bad --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/bad OR NOT err MATCHES "gate\\[0\\].metric")
  message(FATAL_ERROR "bad gates file: exit ${rc}\n${err}")
endif()
