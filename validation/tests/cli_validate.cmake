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
# The README's one-case command: no gates unless --gates names a file, so it passes.
execute_process(COMMAND ${TOOL} compare ${SRC}/cases/pressed_sand.toml --constants lattice
                --out ${OUT}/one_case --no-figures --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/one_case/summary.md)
  message(FATAL_ERROR "compare without --gates: exit ${rc}\n${out}${err}")
endif()
# One case's report has the suite's keys, its list of convergence studies empty.
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/declared_header.cmake)
expect_as_declared(${TOOL} strain/summary.json ${OUT}/one_case/summary.json)
expect_as_declared(${TOOL} report.vtm ${OUT}/one_case/report.vtm)
# A stale DISPLAY (set, no X server behind it): VTK would abort; the report is written whole,
# the pictures are not, and the exit code says so (issue 19 #6).
set(ENV{DISPLAY} ":987")
execute_process(COMMAND ${TOOL} compare ${SRC}/cases/pressed_sand.toml --constants lattice
                --out ${OUT}/stale_display --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
unset(ENV{DISPLAY})
if(NOT rc EQUAL 1 OR NOT EXISTS ${OUT}/stale_display/summary.json
   OR NOT err MATCHES "DISPLAY=:987 is set but no X server answers")
  message(FATAL_ERROR "stale DISPLAY: exit ${rc}, expected 1 with the report written\n${out}${err}")
endif()
file(WRITE ${OUT}/bad.toml "[[gate]]\nname = \"x\"\n")
execute_process(COMMAND ${TOOL} compare ${SRC}/cases/pressed_sand.toml --gates ${OUT}/bad.toml
                --out ${OUT}/bad --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/bad OR NOT err MATCHES "gate\\[0\\].metric")
  message(FATAL_ERROR "bad gates file: exit ${rc}\n${err}")
endif()

# A suite's convergence studies: a load factor outside (0, 1] and two studies of one name are
# refused (exit 2, file and key named, nothing written).
set(study "case = \"${SRC}/cases/pressed_sand.toml\"\nrefine = [1, 2, 4]\n")
file(WRITE ${OUT}/suite_bad_load.toml "[[convergence]]\nname = \"a\"\n${study}load_factor = 1.5\n")
execute_process(COMMAND ${TOOL} suite --suite ${OUT}/suite_bad_load.toml --out ${OUT}/bad_load
                --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/bad_load OR NOT err MATCHES "suite_bad_load.toml"
   OR NOT err MATCHES "convergence\\[0\\]\\.load_factor" OR NOT err MATCHES "1.5")
  message(FATAL_ERROR "load_factor 1.5: exit ${rc}\n${err}")
endif()
file(WRITE ${OUT}/suite_twice.toml
     "[[convergence]]\nname = \"a\"\n${study}\n[[convergence]]\nname = \"a\"\n${study}")
execute_process(COMMAND ${TOOL} suite --suite ${OUT}/suite_twice.toml --out ${OUT}/twice --quiet
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/twice OR NOT err MATCHES "convergence\\[1\\]\\.name")
  message(FATAL_ERROR "two convergence studies named a: exit ${rc}\n${err}")
endif()

# figures: an unknown figure id and an unknown key in a figure file are refused (exit 2, the id
# or key named, nothing written).
execute_process(COMMAND ${TOOL} figures 9-9 --suite ${SRC}/validation/figures_ci.toml
                --out ${OUT}/fig_bad_id --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/fig_bad_id OR NOT err MATCHES "9-9")
  message(FATAL_ERROR "unknown figure id: exit ${rc}\n${err}")
endif()
file(READ ${SRC}/validation/figures_ci.toml figs)
string(REPLACE "claims = \"wear_suite_ci.toml\"" "claims = \"${SRC}/validation/wear_suite_ci.toml\""
       figs "${figs}")
string(REPLACE "../cases/" "${SRC}/cases/" figs "${figs}")
string(REPLACE "kind = \"microstructure\"" "kind = \"microstructure\"\ncolour = \"red\"" figs
       "${figs}")
file(WRITE ${OUT}/figs_bad.toml "${figs}")
execute_process(COMMAND ${TOOL} figures --suite ${OUT}/figs_bad.toml --out ${OUT}/fig_bad_key
                --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/fig_bad_key OR NOT err MATCHES "colour")
  message(FATAL_ERROR "unknown key in a figure file: exit ${rc}\n${err}")
endif()
# Legend labels: one per value, else exit 2 naming the key and the count wanted.
string(REPLACE "colour = \"red\"" "" figs "${figs}")
string(REPLACE "labels = [\"SiC in Al\"]" "labels = [\"SiC in Al\", \"extra\"]" figs "${figs}")
file(WRITE ${OUT}/figs_bad_labels.toml "${figs}")
execute_process(COMMAND ${TOOL} figures --suite ${OUT}/figs_bad_labels.toml
                --out ${OUT}/fig_bad_labels --quiet RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS ${OUT}/fig_bad_labels OR NOT err MATCHES "labels"
   OR NOT err MATCHES "one legend entry per value \\(1\\)")
  message(FATAL_ERROR "labels of the wrong length: exit ${rc}\n${err}")
endif()

# --version: exit 0, the tool's name and the commit it was built from.
execute_process(COMMAND ${TOOL} --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "msdm-validate [0-9]+\\.[0-9]+\\.[0-9]+\\+([0-9a-f]+|unknown)")
  message(FATAL_ERROR "--version: exit ${rc}: ${out}${err}")
endif()
# A ladder file that is its own base (directly, or as here through another) is refused with
# exit 2 naming the key, not followed until the stack overflows.
file(WRITE ${OUT}/ladder_a.toml "base = \"ladder_b.toml\"\n")
file(WRITE ${OUT}/ladder_b.toml "base = \"ladder_a.toml\"\n")
execute_process(COMMAND ${TOOL} ladder --ladder ${OUT}/ladder_a.toml --out ${OUT}/cycle --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "'base'" OR NOT err MATCHES "cycle" OR EXISTS ${OUT}/cycle)
  message(FATAL_ERROR "ladder base cycle: exit ${rc}\n${out}${err}")
endif()
# `summary` on a folder that holds no wear report: exit 2 naming the file.
execute_process(COMMAND ${TOOL} summary ${OUT}/one_case RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "summary.json" OR NOT err MATCHES "msdm-validate wear")
  message(FATAL_ERROR "summary of a strain report: exit ${rc}\n${out}${err}")
endif()
