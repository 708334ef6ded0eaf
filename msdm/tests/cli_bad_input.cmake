# Bad input through the tool: exit code 2, a message naming file, line and key, and no run
# folder at all. Invoked by ctest with -DMSDM=<tool> -DSRC=<source dir> -DOUT=<scratch dir>.
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
file(COPY ${SRC}/cases/materials.toml DESTINATION ${OUT})
file(READ ${SRC}/cases/pressed_sand.toml good)

function(expect_refused name text expected)
  file(WRITE ${OUT}/${name}.toml "${text}")
  execute_process(COMMAND ${MSDM} run ${OUT}/${name}.toml --out ${OUT}/run_${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${name}: exit code ${rc}, expected 2\n${out}${err}")
  endif()
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${name}: message lacks '${expected}':\n${err}")
  endif()
  if(EXISTS ${OUT}/run_${name})
    message(FATAL_ERROR "${name}: a run folder was written for bad input")
  endif()
endfunction()

string(REPLACE "nx = 100" "nx = 100\nny_typo = 3" unknown "${good}")
expect_refused(unknown_key "${unknown}" "key 'block.ny_typo' = (unknown key)")
string(REPLACE "force_N = 0.02" "force_N = -0.02" negative "${good}")
expect_refused(negative_force "${negative}" "key 'grain.force_N' = -0.02: must be > 0")
string(REPLACE "[solver]" "[solver]\ndt_s = 1.0" big_dt "${good}")
expect_refused(dt_above_limit "${big_dt}" "key 'solver.dt_s' = 1: must be in (0, ")

# Sizes inside the ranges but beyond the memory (issue 19 #10): refused by `check` and `run`
# with the estimate, before anything is allocated.
string(REPLACE "nx = 100\nny = 50" "nx = 20000\nny = 20000" huge "${good}")
expect_refused(huge_block "${huge}" "key '(memory)' = 400000100 sites: needs about")
file(WRITE ${OUT}/huge_check.toml "${huge}")
execute_process(COMMAND ${MSDM} check ${OUT}/huge_check.toml RESULT_VARIABLE rc ERROR_VARIABLE err
                OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "more than the .* this machine has available")
  message(FATAL_ERROR "check of a 20000 x 20000 block: exit code ${rc}\n${err}")
endif()
execute_process(COMMAND ${MSDM} run ${SRC}/cases/pressed_sand.toml --out ${OUT}/run_small_budget
                --max-memory 1M RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "allowed by --max-memory" OR EXISTS ${OUT}/run_small_budget)
  message(FATAL_ERROR "--max-memory 1M: exit code ${rc}\n${err}")
endif()
# A value of 100 KB is named by its start and its length, not echoed whole (issue 19 #12).
string(REPEAT "x" 100000 long_name)
string(REPLACE "material = \"Al6061\"" "material = \"${long_name}\"" long "${good}")
expect_refused(long_value "${long}" "... (100002 characters in all)")

# Command-line errors are bad input too.
execute_process(COMMAND ${MSDM} run RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "missing arguments: exit code ${rc}, expected 2")
endif()
execute_process(COMMAND ${MSDM} calibrate Unobtainium --materials ${SRC}/cases/materials.toml
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "known: Al6061")
  message(FATAL_ERROR "unknown material: exit code ${rc}\n${err}")
endif()
execute_process(COMMAND ${MSDM} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "calibrate")
  message(FATAL_ERROR "--help: exit code ${rc}\n${out}")
endif()

# A bad --out is bad input, found before any solve: a file where the folder should be, a path
# below a file, an empty path. Exit 2, '--out' named, the file left as it was.
file(WRITE ${OUT}/a_file "keep me\n")
foreach(bad "${OUT}/a_file" "${OUT}/a_file/below" "")
  execute_process(COMMAND ${MSDM} run ${SRC}/cases/pressed_sand.toml --out "${bad}"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "'--out'")
    message(FATAL_ERROR "--out '${bad}': exit code ${rc}, expected 2 naming --out\n${err}")
  endif()
endforeach()
file(READ ${OUT}/a_file kept)
if(NOT kept STREQUAL "keep me\n")
  message(FATAL_ERROR "--out onto a file changed the file")
endif()

# A rubber-wheel key's range: the entry ramp (wheel travel in spacings) cannot be negative.
file(READ ${SRC}/cases/g65/single_D2.toml g65)
string(REPLACE "../materials.toml" "materials.toml" g65 "${g65}")
string(REPLACE "[wheel]" "[wheel]\nentry_ramp_spacings = -1.0" bad_ramp "${g65}")
expect_refused(negative_entry_ramp "${bad_ramp}" "key 'wheel.entry_ramp_spacings' = -1: must be in [0, ")
# The entry spread must leave the last grain a path across the specimen (109 sites, 3-site grains).
string(REPLACE "[wheel]" "[wheel]\nentry_spread_spacings = 103.0" far_spread "${g65}")
expect_refused(entry_spread_past_the_path "${far_spread}" "key 'wheel.entry_spread_spacings' = 103: must be below nx - 3 - grain_sites = 103 for this specimen")
string(REPLACE "[wheel]" "[wheel]\nentry_spread_spacings = -2.0" negative_spread "${g65}")
expect_refused(negative_entry_spread "${negative_spread}" "key 'wheel.entry_spread_spacings' = -2: must be in [0, ")
# A periodic specimen: a named choice, no entry spread (its grains start along the whole period),
# and a period that holds a grain and its contact reach twice.
string(REPLACE "[specimen]" "[specimen]\nsides = \"open\"" bad_sides "${g65}")
expect_refused(unknown_sides "${bad_sides}" "key 'specimen.sides' = \"open\": must be one of \"fixed\", \"periodic\"")
string(REPLACE "[specimen]" "[specimen]\nsides = \"periodic\"" periodic "${g65}")
string(REPLACE "[wheel]" "[wheel]\nentry_spread_spacings = 10.0" periodic_spread "${periodic}")
expect_refused(periodic_with_entry_spread "${periodic_spread}" "key 'wheel.entry_spread_spacings' = 10: must be 0 with specimen.sides = \"periodic\"")
string(REPLACE "nx = 109" "nx = 19" periodic_narrow "${periodic}")
expect_refused(periodic_too_narrow "${periodic_narrow}" "key 'specimen.nx' = 19: must be at least 4 grain_sites + 8 = 20 with specimen.sides = \"periodic\"")

# The wheel's drag is one of three rules, named (the case's own drive line dropped first).
string(REGEX REPLACE "\ndrive = [^\n]*" "" g65 "${g65}")
string(REPLACE "[wheel]" "[wheel]\ndrive = \"rolling\"" bad_drive "${g65}")
expect_refused(unknown_drive "${bad_drive}" "key 'wheel.drive' = \"rolling\": must be one of \"velocity_reset\", \"kinematic\", \"friction\"")
# A friction coefficient belongs to the friction drag (the physical default) only, and is not
# negative.
string(REPLACE "[wheel]" "[wheel]\ndrive = \"kinematic\"\nfriction = 0.5" stray_friction "${g65}")
expect_refused(friction_without_its_drive "${stray_friction}" "key 'wheel.friction' = 0.5: applies to drive = \"friction\" or \"friction_row\" only; this case's drive is \"kinematic\"")
string(REPLACE "[wheel]" "[wheel]\ndrive = \"friction\"\nfriction = -0.5" bad_friction "${g65}")
expect_refused(negative_friction "${bad_friction}" "key 'wheel.friction' = -0.5: must be in [0, 10]")
