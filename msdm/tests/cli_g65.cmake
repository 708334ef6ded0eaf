# The rubber-wheel runner end to end: a single run with its movie, a sweep that is interrupted
# (SIGINT) and resumed, the same sweep split over MPI ranks, and bad input (exit 2, nothing
# written). Finished runs must agree to the bit: passes.csv holds no timings.
# Invoked by ctest with -DMSDM=<tool> -DSRC=<source dir> -DOUT=<scratch dir> [-DMPIEXEC=...].
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
# The thesis-era numerics (mass scale 4000, uniform surfaces, the fixed boundary, the `surface`
# depth limit, the velocity-reset drag), named: the interrupt tests below rely on runs of about
# the lengths they had.
set(head "problem = \"g65\"\nmaterials = \"${SRC}/cases/materials.toml\"\n[lattice]\nstencil = \"moore\"\nplane = \"strain\"\nspacing_m = 100e-6\nmass_scale = 4000.0\nsurface = \"uniform\"\n[specimen]\nmaterial = \"Al6061\"\nnx = 30\nny = 12\nboundary = \"fixed\"\n[wheel]\ndrive = \"velocity_reset\"\nentry_ramp_spacings = 0.0\nload_N = 130.0\ndepth_limit = \"surface\"\n")

# Every run of sweep folder 'b' must match the uninterrupted serial sweep bit for bit.
function(expect_same_runs_as ref b what)
  foreach(s 1 2 3)
    foreach(f passes.csv worn_sites.csv)
      execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                              ${OUT}/${ref}/runs/seed-${s}/${f}
                              ${OUT}/${b}/runs/seed-${s}/${f} RESULT_VARIABLE diff)
      if(NOT diff EQUAL 0)
        message(FATAL_ERROR "seed ${s}: ${what}'s ${f} differs from the uninterrupted serial sweep")
      endif()
    endforeach()
  endforeach()
endfunction()
function(expect_same_runs b what)
  expect_same_runs_as(straight ${b} "${what}")
endfunction()

include(${CMAKE_CURRENT_LIST_DIR}/cli_common.cmake)

# Runs the command after 'out_var' in the background and sends it SIGINT as soon as the shell
# test 'ready' holds (the run is then inside the part the test means to cut), so where the cut
# lands does not depend on the machine's speed. rc_var: the command's own exit code (130 when
# the interrupt was honoured; 0 if it finished before 'ready' held); out_var: its output.
function(run_interrupted_when ready rc_var out_var)
  execute_process(COMMAND sh -c "\"$@\" & pid=$!; until ${ready} || ! kill -0 $pid 2>/dev/null; do sleep 0.01; done; kill -INT $pid 2>/dev/null; wait $pid" sh ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${rc_var} ${rc} PARENT_SCOPE)
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

# 1. One run with a .pvd movie of its first pass.
file(WRITE ${OUT}/single.toml "${head}[sand]\ngrains = 2\n[output]\nmovie_pass = 1\nframes_per_pass = 5\n")
run_ok(${MSDM} run ${OUT}/single.toml --out ${OUT}/single --quiet)
foreach(f summary.json passes.csv final.vtu pass1.pvd history.csv worn_sites.csv log.txt)
  if(NOT EXISTS ${OUT}/single/${f})
    message(FATAL_ERROR "single run: ${f} missing")
  endif()
endforeach()
# Its summary.json holds exactly the declared keys (`msdm schema summary.json --check`), its
# passes.csv and history.csv headers are the declared columns.
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/declared_header.cmake)
expect_as_declared(${MSDM} summary.json ${OUT}/single/summary.json)
expect_as_declared(${MSDM} lattice.vtu ${OUT}/single/final.vtu)
expect_declared_header(${MSDM} passes.csv ${OUT}/single/passes.csv ncols)
expect_declared_header(${MSDM} history.csv ${OUT}/single/history.csv ncols)
expect_declared_header(${MSDM} worn_sites.csv ${OUT}/single/worn_sites.csv ncols)
# The run's own record: a log with one line per pass and the outcome, a time history with a
# row per wear check (issue 16).
file(READ ${OUT}/single/log.txt log)
if(NOT log MATCHES "pass 1/2: " OR NOT log MATCHES "pass 2/2: " OR NOT log MATCHES "\ndone: worn"
   OR NOT log MATCHES "resolved inputs: resolved_case.txt")
  message(FATAL_ERROR "single run: log.txt\n${log}")
endif()
file(STRINGS ${OUT}/single/history.csv hist)
list(GET hist 0 hist_header)
list(LENGTH hist hist_rows)
if(NOT hist_header STREQUAL "pass,step_in_pass,step,time_s,kinetic_J,internal_J,ke_ie,worn_sites,sand_lost_sites,broken_bonds"
   OR hist_rows LESS 10)
  message(FATAL_ERROR "single run: history.csv has ${hist_rows} lines, header ${hist_header}")
endif()
# The steady-state rate: two passes give a rate and no interval (null), per-pass seconds.
file(READ ${OUT}/single/summary.json js)
string(JSON rate GET "${js}" wear_rate rate)
string(JSON ci TYPE "${js}" wear_rate ci95_half)
string(JSON per_pass GET "${js}" timings_s per_pass)
if(NOT rate GREATER_EQUAL 0 OR NOT ci STREQUAL "NULL" OR NOT per_pass GREATER 0)
  message(FATAL_ERROR "single run: wear_rate ${rate}, ci95_half ${ci}, per_pass ${per_pass}")
endif()
# The convergence check in grains: with 2 passes only the whole run is listed.
string(JSON nby LENGTH "${js}" wear_rate by_passes)
string(JSON last GET "${js}" wear_rate by_passes 0 rate)
if(NOT nby EQUAL 1 OR NOT last EQUAL rate)
  message(FATAL_ERROR "single run: wear_rate.by_passes has ${nby} entries, last rate ${last}")
endif()
file(GLOB frames ${OUT}/single/movie/*.vtu)
list(LENGTH frames nframes)
if(nframes LESS 5)
  message(FATAL_ERROR "single run: ${nframes} movie frames, expected at least 5")
endif()
list(GET frames 0 frame)
expect_as_declared(${MSDM} frame.vtu ${frame})

# A folder of an earlier run is refused unless --overwrite, which clears it (issue 16).
execute_process(COMMAND ${MSDM} run ${OUT}/single.toml --out ${OUT}/single --quiet
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "is not empty" OR NOT err MATCHES "--overwrite")
  message(FATAL_ERROR "rerun into a run folder: exit code ${rc}, expected 2\n${err}")
endif()
file(WRITE ${OUT}/single/movie/stale_frame.vtu "from an earlier run")
run_ok(${MSDM} run ${OUT}/single.toml --out ${OUT}/single --quiet --overwrite)
if(EXISTS ${OUT}/single/movie/stale_frame.vtu OR NOT EXISTS ${OUT}/single/summary.json)
  message(FATAL_ERROR "--overwrite did not clear the folder or did not write the run")
endif()

# 2. A sweep straight through, and the same sweep interrupted and resumed. Enough grains that
# the sweep takes a few seconds, so the interrupt after one second lands inside it.
file(WRITE ${OUT}/sweep.toml "${head}[sand]\ngrains = 30\n[sweep]\nseed = [1, 2, 3]\n")
run_ok(${MSDM} --threads 1 run ${OUT}/sweep.toml --out ${OUT}/straight --jobs 1 --quiet)
# --threads reaches the sweep's worker (OpenMP's thread count is per thread: a worker started
# without it ran on every core).
file(READ ${OUT}/straight/runs/seed-2/summary.json js)
string(JSON threads GET "${js}" threads)
if(NOT threads EQUAL 1)
  message(FATAL_ERROR "msdm --threads 1 run SWEEP --jobs 1: a run used ${threads} threads")
endif()
# 30 passes: the rate on the first 6, 12, 18, 24 passes and on all 30, the last the run's rate.
file(READ ${OUT}/straight/runs/seed-1/summary.json js)
string(JSON nby LENGTH "${js}" wear_rate by_passes)
string(JSON first GET "${js}" wear_rate by_passes 0 passes)
string(JSON last_n GET "${js}" wear_rate by_passes 4 passes)
string(JSON last GET "${js}" wear_rate by_passes 4 rate)
string(JSON rate GET "${js}" wear_rate rate)
if(NOT nby EQUAL 5 OR NOT first EQUAL 6 OR NOT last_n EQUAL 30 OR NOT last EQUAL rate)
  message(FATAL_ERROR "30-pass run: by_passes ${nby} entries, first ${first}, last ${last_n} "
                      "passes at rate ${last} (run: ${rate})")
endif()
# The docs' tables from a sweep folder (docs/g65.md): one row per run.
find_program(PYTHON3 python3 REQUIRED)
foreach(script rates_table.py pass_blocks.py run_in_check.py run_rows.py)
  execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/${script} ${OUT}/straight
                  RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
  string(REGEX MATCHALL "\n\\| (Al6061|seed-[123]) \\|" rows "${table}")
  list(LENGTH rows nrows)
  if(NOT rc EQUAL 0 OR NOT nrows EQUAL 3)
    message(FATAL_ERROR "scripts/${script}: exit ${rc}, ${nrows} rows\n${table}${err}")
  endif()
endforeach()
# Where the grains went, by blocks (docs/g65.md, "Grains caught in the entry's pit"): a number
# per run and block of 10 passes; a column passes.csv does not have is refused, naming it.
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/pass_blocks.py ${OUT}/straight 10 --column
                        grain_travel_spacings
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
string(REGEX MATCHALL "\n\\| seed-[123] \\| [0-9.]+ \\| [0-9.]+ \\| [0-9.]+ \\|" rows "${table}")
list(LENGTH rows nrows)
if(NOT rc EQUAL 0 OR NOT nrows EQUAL 3)
  message(FATAL_ERROR "pass_blocks.py --column grain_travel_spacings: exit ${rc}, ${nrows} "
                      "rows of 3 blocks\n${table}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/pass_blocks.py ${OUT}/straight --column
                        no_such_column
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "has no column 'no_such_column'; it has: pass, steps")
  message(FATAL_ERROR "pass_blocks.py --column no_such_column: exit ${rc}\n${err}")
endif()
# Where a run wore (scripts/worn_columns.py, docs/g65.md): its count of the final.vtu's worn
# specimen sites is the summary's (this fixed-boundary specimen has no absorbing layers), and
# its bands of 10 columns add up to it.
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/worn_columns.py ${OUT}/straight/runs/seed-1 10
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
string(JSON worn GET "${js}" wear worn_sites)
string(REGEX MATCH "30 columns, ([0-9]+) worn specimen sites \\(0 more" m "${table}")
set(listed "${CMAKE_MATCH_1}")
string(REGEX MATCHALL "\n[0-9]+,[0-9]+,[0-9]+,-?[0-9]+" bands "${table}")
set(band_sum 0)
foreach(b ${bands})
  string(REGEX REPLACE "\n[0-9]+,[0-9]+,([0-9]+),.*" "\\1" n "${b}")
  math(EXPR band_sum "${band_sum} + ${n}")
endforeach()
list(LENGTH bands nbands)
if(NOT rc EQUAL 0 OR NOT worn GREATER 0 OR NOT listed EQUAL worn OR NOT band_sum EQUAL worn
   OR NOT nbands EQUAL 3)
  message(FATAL_ERROR "scripts/worn_columns.py: exit ${rc}, ${listed} worn (summary ${worn}), "
                      "${nbands} bands adding to ${band_sum}\n${table}${err}")
endif()
# worn_sites.csv lists the same sites: per pass as passes.csv counts them, per band of columns
# as final.vtu holds them.
execute_process(COMMAND ${PYTHON3} -c "import csv, collections, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + '/worn_sites.csv')))
by_pass = collections.Counter(int(r['pass']) for r in rows)
passes = {int(r['pass']): int(r['worn_sites']) for r in csv.DictReader(open(d + '/passes.csv'))}
bands = collections.Counter(int(r['column']) // 10 for r in rows)
print(';'.join(str(bands[b]) for b in range(3)))
sys.exit(0 if all(by_pass[k] == n for k, n in passes.items()) and len(rows) == sum(passes.values())
         else f'per pass {dict(by_pass)}, passes.csv {passes}')"
                        ${OUT}/straight/runs/seed-1
                RESULT_VARIABLE rc OUTPUT_VARIABLE csv_bands ERROR_VARIABLE err)
string(REGEX REPLACE "\n[0-9]+,[0-9]+,([0-9]+),-?[0-9]+" "\\1;" vtu_bands "${bands}")
string(REGEX REPLACE ";+$" "" vtu_bands "${vtu_bands}")
string(REGEX REPLACE ";;" ";" vtu_bands "${vtu_bands}")
string(STRIP "${csv_bands}" csv_bands)
if(NOT rc EQUAL 0 OR NOT csv_bands STREQUAL vtu_bands)
  message(FATAL_ERROR "worn_sites.csv: ${err}; bands ${csv_bands}, final.vtu's ${vtu_bands}")
endif()
# scripts/region_blocks.py over blocks of 10 passes (the run's 30): seed 1's entry cells (columns
# 0-9) add up to the first band, its contact cells to the other two.
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/region_blocks.py ${OUT}/straight 10
                        --from-column 10
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
string(REGEX MATCH "\n\\| seed-1 \\| ([^\n]*) \\|\n" row "${table}")
string(REGEX MATCHALL "[0-9.]+ / [0-9.]+" cells "${CMAKE_MATCH_1}")
set(entry_sum 0)
set(contact_sum 0)
foreach(cell ${cells})
  string(REGEX REPLACE "([0-9]+)\\.([0-9]) / ([0-9]+)\\.([0-9])" "\\1\\2;\\3\\4" pair "${cell}")
  list(GET pair 0 e)
  list(GET pair 1 c)
  math(EXPR entry_sum "${entry_sum} + ${e}")
  math(EXPR contact_sum "${contact_sum} + ${c}")
endforeach()
list(LENGTH cells ncells)
list(GET csv_bands 0 band0)
math(EXPR rest "${worn} - ${band0}")
if(NOT rc EQUAL 0 OR NOT ncells EQUAL 3 OR NOT entry_sum EQUAL band0 OR NOT contact_sum EQUAL rest)
  message(FATAL_ERROR "scripts/region_blocks.py: exit ${rc}, entry ${entry_sum} (band ${band0}), "
                      "contact ${contact_sum} (${rest})\n${table}${err}")
endif()
# run_rows.py's worn sites from column 10 on are the last two bands' sum, and a run the sweep
# does not have is exit 2.
string(REGEX REPLACE "\n[0-9]+,[0-9]+,([0-9]+),-?[0-9]+.*" "\\1" first_band "${bands}")
math(EXPR beyond "${worn} - ${first_band}")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/run_rows.py ${OUT}/straight seed-1
                        --beyond-column 10
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "\n\\| seed-1 \\| [^\n]*\\| ${worn} \\| ${beyond} \\| ")
  message(FATAL_ERROR "scripts/run_rows.py: exit ${rc}, expected ${worn} worn, ${beyond} from "
                      "column 10\n${table}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/run_rows.py ${OUT}/straight seed-9
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no run named seed-9")
  message(FATAL_ERROR "scripts/run_rows.py on a run the sweep lacks: exit ${rc}\n${err}")
endif()
# Interrupted inside the first of the three runs: once its log lists a pass (29 of its 30 passes
# still to go). A fixed delay landed between runs once the runs took 0.2 s each.
run_interrupted_when("grep -q '^pass' '${OUT}/resumed/runs/seed-1/log.txt' 2>/dev/null" rc out
                     ${MSDM} run ${OUT}/sweep.toml --out ${OUT}/resumed --jobs 1 --quiet)
set(err "")
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted sweep: exit code ${rc}, expected 130\n${out}${err}")
endif()
file(GLOB partial ${OUT}/resumed/runs/*/checkpoint.bin)
if(NOT partial)
  message(FATAL_ERROR "interrupted sweep left no checkpoint\n${out}${err}")
endif()
# Resuming with an edited case (issue 19 #2): refused before any run, naming what differs. Fewer
# grains too: a run is continued, never cut.
string(REPLACE "load_N = 130.0" "load_N = 131.0" edited_head "${head}")
file(WRITE ${OUT}/sweep_edited.toml "${edited_head}[sand]\ngrains = 30\n[sweep]\nseed = [1, 2, 3]\n")
# `--resume` of 'case' into 'folder' must exit 2 with 'pattern' in its message.
function(expect_resume_refused case folder pattern what)
  execute_process(COMMAND ${MSDM} run ${case} --out ${folder} --jobs 1 --quiet --resume
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: exit code ${rc}, expected 2\n${out}${err}")
  endif()
endfunction()
expect_resume_refused(${OUT}/sweep_edited.toml ${OUT}/resumed
                      "another case \\(inputs that differ: wheel\\)" "resume with an edited case")
file(WRITE ${OUT}/sweep_fewer.toml "${head}[sand]\ngrains = 29\n[sweep]\nseed = [1, 2, 3]\n")
expect_resume_refused(${OUT}/sweep_fewer.toml ${OUT}/resumed
                      "grains and the case asks 29: a run is extended, never cut"
                      "resume with fewer grains")
# A killed writer's temporary file is cleaned when the run starts again: left in the folder of
# a run the interrupt cut short (the first run may have finished within the second).
list(GET partial 0 partial_checkpoint)
get_filename_component(partial_dir ${partial_checkpoint} DIRECTORY)
file(WRITE ${partial_dir}/final.vtu.tmp-99999-0 "left by a SIGKILL")
run_ok(${MSDM} run ${OUT}/sweep.toml --out ${OUT}/resumed --jobs 1 --quiet --resume)
expect_same_runs(resumed "the resumed sweep")
file(GLOB_RECURSE stale ${OUT}/resumed/*.tmp-*)
if(stale)
  message(FATAL_ERROR "temporary files left after the resumed sweep: ${stale}")
endif()
# A sweep killed outright (SIGKILL: no checkpoint, no end) once its second run is under way
# still has a sweep.csv, written when the first run finished: its row carries the straight
# sweep's rate, the two unfinished rows none.
execute_process(COMMAND sh -c "\"$@\" & pid=$!; until grep -q '^pass' '${OUT}/killed/runs/seed-2/log.txt' 2>/dev/null || ! kill -0 $pid 2>/dev/null; do sleep 0.01; done; kill -KILL $pid 2>/dev/null; wait $pid" sh
                        ${MSDM} run ${OUT}/sweep.toml --out ${OUT}/killed --jobs 1 --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# One sweep.csv's wear_rate cell of the run named 'run', into 'out_var'.
function(sweep_rate folder run out_var)
  file(STRINGS ${folder}/sweep.csv lines)
  list(GET lines 0 header)
  string(REPLACE "," ";" columns "${header}")
  list(FIND columns wear_rate k)
  set(found "")
  foreach(line IN LISTS lines)
    # Empty cells kept: a ',' between two is one list element each.
    string(REPLACE ",," ",<empty>," line "${line}")
    string(REPLACE ",," ",<empty>," line "${line}")
    string(REPLACE "," ";" cells "${line}")
    list(GET cells 0 name)
    if(name STREQUAL run)
      list(GET cells ${k} found)
    endif()
  endforeach()
  set(${out_var} "${found}" PARENT_SCOPE)
endfunction()
if(NOT EXISTS ${OUT}/killed/sweep.csv)
  message(FATAL_ERROR "a sweep killed in its second run left no sweep.csv (exit ${rc})\n${out}${err}")
endif()
sweep_rate(${OUT}/straight seed-1 straight_rate)
sweep_rate(${OUT}/killed seed-1 killed_rate)
sweep_rate(${OUT}/killed seed-2 killed_rate_2)
sweep_rate(${OUT}/killed seed-3 killed_rate_3)
if(killed_rate STREQUAL "" OR NOT killed_rate STREQUAL straight_rate
   OR NOT killed_rate_2 STREQUAL "<empty>" OR NOT killed_rate_3 STREQUAL "<empty>")
  message(FATAL_ERROR "killed sweep's sweep.csv: seed-1 rate '${killed_rate}' (straight "
                      "'${straight_rate}'), seed-2 '${killed_rate_2}', seed-3 '${killed_rate_3}'")
endif()
# The docs' rates table of such a folder: the finished run, the others counted.
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/rates_table.py ${OUT}/killed
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
string(REGEX MATCHALL "\n\\| Al6061 \\|" rows "${table}")
list(LENGTH rows nrows)
if(NOT rc EQUAL 0 OR NOT nrows EQUAL 1 OR NOT table MATCHES "\\(2 unfinished runs left out\\)")
  message(FATAL_ERROR "scripts/rates_table.py on the killed sweep: exit ${rc}, ${nrows} rows\n${table}${err}")
endif()
# A finished run is "already complete" only for the case that wrote it.
file(WRITE ${OUT}/single_edited.toml "${edited_head}[sand]\ngrains = 2\n[output]\nmovie_pass = 1\nframes_per_pass = 5\n")
expect_resume_refused(${OUT}/single_edited.toml ${OUT}/single "inputs that differ: wheel"
                      "'already complete' for an edited case")
# A case that asks more grains of a finished run extends it from the final state it kept
# (checkpoint.bin): the same passes and history as a straight run of as many grains.
file(WRITE ${OUT}/single3.toml "${head}[sand]\ngrains = 3\n[output]\nmovie_pass = 1\nframes_per_pass = 5\n")
run_ok(${MSDM} run ${OUT}/single3.toml --out ${OUT}/single3_straight --quiet)
file(COPY ${OUT}/single/ DESTINATION ${OUT}/extended) # the 2-grain run, kept for the tests below
if(NOT EXISTS ${OUT}/extended/checkpoint.bin)
  message(FATAL_ERROR "a finished run kept no final state (checkpoint.bin)")
endif()
run_ok(${MSDM} run ${OUT}/single3.toml --out ${OUT}/extended --quiet --resume)
foreach(f passes.csv history.csv worn_sites.csv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/single3_straight/${f}
                          ${OUT}/extended/${f} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "the run extended from 2 to 3 grains: ${f} differs from a straight run")
  endif()
endforeach()
# Its wall time is the whole run's: the 2-grain run's total and this invocation's (a summary
# that gave the last invocation alone fails it).
execute_process(COMMAND ${PYTHON3} -c "import json, sys
a, b = (json.load(open(f))['timings_s'] for f in sys.argv[1:])
ok = b['this_invocation'] > 0 and b['total'] == a['total'] + b['this_invocation']
sys.exit(0 if ok else f'2 grains {a}, extended to 3 {b}')"
                        ${OUT}/single/summary.json ${OUT}/extended/summary.json
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the extended run's timings_s: ${err}")
endif()
file(READ ${OUT}/extended/log.txt log)
if(NOT log MATCHES "\nresumed .* \\(pass 3 of 3 grains\\)\npass 3/3: ")
  message(FATAL_ERROR "the extended run's log.txt\n${log}")
endif()
# A damaged wall-time record does not stop the extension: the log says the total is the last
# invocation's, and the summary's total is that invocation's.
file(COPY ${OUT}/single/ DESTINATION ${OUT}/extended_damaged)
file(WRITE ${OUT}/extended_damaged/checkpoint_wall_s.txt "not a time\n")
run_ok(${MSDM} run ${OUT}/single3.toml --out ${OUT}/extended_damaged --quiet --resume)
file(READ ${OUT}/extended_damaged/log.txt log)
execute_process(COMMAND ${PYTHON3} -c "import json, sys
t = json.load(open(sys.argv[1]))['timings_s']
sys.exit(0 if t['total'] == t['this_invocation'] > 0 else str(t))"
                        ${OUT}/extended_damaged/summary.json RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT log MATCHES "no readable checkpoint_wall_s.txt beside the checkpoint")
  message(FATAL_ERROR "extension with a damaged checkpoint_wall_s.txt: ${err}\n${log}")
endif()
# A run begun by an msdm that wrote no worn_sites.csv is extended all the same: its file holds the
# new passes' sites, those of the straight run's pass 3, and the log says where it starts.
file(COPY ${OUT}/single/ DESTINATION ${OUT}/extended_late)
file(REMOVE ${OUT}/extended_late/worn_sites.csv)
run_ok(${MSDM} run ${OUT}/single3.toml --out ${OUT}/extended_late --quiet --resume)
file(STRINGS ${OUT}/single3_straight/worn_sites.csv straight_worn)
list(FILTER straight_worn INCLUDE REGEX "^(pass,|3,)")
file(STRINGS ${OUT}/extended_late/worn_sites.csv late_worn)
file(READ ${OUT}/extended_late/log.txt log)
if(NOT late_worn STREQUAL straight_worn OR NOT log MATCHES "worn_sites.csv starts at step [0-9]+")
  message(FATAL_ERROR "extension without worn_sites.csv: ${late_worn} (straight pass 3: "
                      "${straight_worn})\n${log}")
endif()
# Without its final state a finished run cannot be extended: refused by name, left as it was.
file(REMOVE ${OUT}/extended/checkpoint.bin)
string(REPLACE "grains = 3" "grains = 4" single4 "${head}[sand]\ngrains = 3\n")
file(WRITE ${OUT}/single4.toml "${single4}")
expect_resume_refused(${OUT}/single4.toml ${OUT}/extended "without its final state"
                      "extending a run without its final state")
if(NOT EXISTS ${OUT}/extended/summary.json)
  message(FATAL_ERROR "a refused extension removed the finished run's summary.json")
endif()

# A run interrupted inside its movie pass and resumed lists every frame, as a straight run does
# (issue 19 #9): interrupted once the first of pass 1's 20 frames is written.
string(REPLACE "nx = 30\nny = 12" "nx = 300\nny = 30" movie_head "${head}")
file(WRITE ${OUT}/movie.toml "${movie_head}[sand]\ngrains = 2\n[output]\nmovie_pass = 1\nframes_per_pass = 20\n")
run_ok(${MSDM} run ${OUT}/movie.toml --out ${OUT}/movie_straight --quiet)
run_interrupted_when("ls '${OUT}/movie_resumed/movie/'*.vtu > /dev/null 2>&1" rc out
                     ${MSDM} run ${OUT}/movie.toml --out ${OUT}/movie_resumed --quiet)
if(NOT rc EQUAL 130)
  message(FATAL_ERROR "interrupted movie run: exit code ${rc}, expected 130\n${out}")
endif()
run_ok(${MSDM} run ${OUT}/movie.toml --out ${OUT}/movie_resumed --quiet --resume)
# The history too: the resumed run drops its rows past the checkpoint and repeats them.
foreach(f pass1.pvd passes.csv history.csv worn_sites.csv)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/movie_straight/${f}
                          ${OUT}/movie_resumed/${f} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    file(READ ${OUT}/movie_resumed/${f} got)
    message(FATAL_ERROR "resumed movie run: ${f} differs from the straight run\n${got}")
  endif()
endforeach()
file(READ ${OUT}/movie_resumed/log.txt log)
string(REGEX MATCHALL "pass 2/2: " twice "${log}")
list(LENGTH twice n2)
if(NOT log MATCHES "\nresumed .* from the checkpoint at step [0-9]+ \\(pass 1 of 2 grains\\)\n"
   OR NOT n2 EQUAL 1)
  message(FATAL_ERROR "resumed movie run: log.txt\n${log}")
endif()

# 3. The same sweep under MPI, two ranks (when an MPI launcher is present).
if(MPIEXEC)
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
  set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
  run_ok(${MPIEXEC} --oversubscribe -np 2 ${MSDM} run ${OUT}/sweep.toml --out ${OUT}/mpi
         --jobs 1 --quiet)
  expect_same_runs(mpi "the 2-rank MPI sweep")
  # Interrupted on every rank (what Ctrl-C in a terminal does): 130, and a resume completes it
  # bit-identically (issue 19 #12). On the movie case's larger lattice, so that the interrupt
  # after 1.5 s lands inside the runs (the sweep above takes 0.3 s per run).
  file(WRITE ${OUT}/sweep_long.toml "${movie_head}[sand]\ngrains = 4\n[sweep]\nseed = [1, 2, 3]\n")
  run_ok(${MSDM} run ${OUT}/sweep_long.toml --out ${OUT}/straight_long --jobs 1 --quiet)
  execute_process(COMMAND sh -c "${MPIEXEC} --oversubscribe -np 2 ${MSDM} run ${OUT}/sweep_long.toml --out ${OUT}/mpi_intr --jobs 1 --quiet & m=$!; sleep 1.5; pkill -INT -f '^${MSDM} run .*mpi_intr'; wait $m"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 130)
    message(FATAL_ERROR "interrupted MPI sweep: exit code ${rc}, expected 130\n${out}${err}")
  endif()
  run_ok(${MPIEXEC} --oversubscribe -np 2 ${MSDM} run ${OUT}/sweep_long.toml --out ${OUT}/mpi_intr
         --jobs 1 --quiet --resume)
  expect_same_runs_as(straight_long mpi_intr "the interrupted and resumed MPI sweep")
  file(READ ${OUT}/mpi/sweep.csv table)
  string(REGEX MATCHALL ",done\n" done "${table}")
  list(LENGTH done ndone)
  if(NOT ndone EQUAL 3)
    message(FATAL_ERROR "MPI sweep table lists ${ndone} finished runs, expected 3\n${table}")
  endif()
endif()

# 4. Bad input: exit 2, a message naming key and value, no folder.
file(WRITE ${OUT}/bad.toml "${head}[sand]\ngrains = 2\ngrain_colour = 1\n")
execute_process(COMMAND ${MSDM} run ${OUT}/bad.toml --out ${OUT}/bad RESULT_VARIABLE rc
                ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "sand.grain_colour" OR EXISTS ${OUT}/bad)
  message(FATAL_ERROR "unknown key: exit code ${rc}\n${err}")
endif()
file(MAKE_DIRECTORY ${OUT}/corrupt)
# The case that wrote it, as a resumable folder has it, so the checkpoint itself is read.
file(COPY ${OUT}/single/resolved_case.txt DESTINATION ${OUT}/corrupt)
file(WRITE ${OUT}/corrupt/checkpoint.bin "MSDMCKQ2 but nothing after")
execute_process(COMMAND ${MSDM} run ${OUT}/single.toml --out ${OUT}/corrupt --resume
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "checkpoint.bin" OR NOT err MATCHES "bad header")
  message(FATAL_ERROR "corrupt checkpoint: exit code ${rc}, expected 2\n${err}")
endif()
# A checkpoint of the previous format (2026-12-25: one grain body) is refused by name.
file(WRITE ${OUT}/corrupt/checkpoint.bin "MSDMCKP2 written by an older msdm")
execute_process(COMMAND ${MSDM} run ${OUT}/single.toml --out ${OUT}/corrupt --resume
                RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "checkpoint of format 2, this msdm reads format 5")
  message(FATAL_ERROR "old checkpoint: exit code ${rc}, expected 2\n${err}")
endif()
if(EXISTS ${OUT}/corrupt/summary.json)
  message(FATAL_ERROR "corrupt checkpoint: a summary was written")
endif()
