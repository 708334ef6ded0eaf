# scripts/record_runs.py on a constructed sweep: finished runs are appended to a record once
# (named TAG-RUN, the sweep's digits kept, run_in_settled from u_run_in), unfinished ones (and
# one being extended) are not, a second call adds nothing, and mass_scale_rule.py reads the
# record it made. A record with other columns and a folder without sweep.csv are errors.
find_program(PYTHON3 python3 REQUIRED)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/sweep)
file(WRITE ${OUT}/sweep/sweep.csv "run,material,hardness_HRC,load_N,speed_m_s,seed,dt_factor,worn_sites,mean_sand_damage_pct,wear_rate,wear_rate_u_stat,wear_rate_u_run_in,mass_scale,status
mass_scale-125_seed-6,Al6061,21,100,2.39,6,1,970,38.0556,0.103021,0.0164288,0.0287211,125,done
mass_scale-125_seed-7,Al6061,21,100,2.39,7,1,1046,32.2222,0.124721,0.0194342,0,125,done
mass_scale-62.5_seed-6,Al6061,21,100,2.39,6,1,,,,,,62.5,not run
mass_scale-62.5_seed-7,Al6061,21,100,2.39,7,1,864,29.2593,0.108248,0.0139224,0.0155913,62.5,done
")
# Finished runs have a summary.json; 62.5's seed 7 is being extended (its row is the earlier
# run's, its summary away until it ends) and is not recorded.
foreach(run mass_scale-125_seed-6 mass_scale-125_seed-7)
  file(WRITE ${OUT}/sweep/runs/${run}/summary.json "{}")
endforeach()
set(record ${OUT}/record.csv)
set(study "study.toml (with seed = [6; 7])")
foreach(call first second)
  execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/record_runs.py ${record} ${OUT}/sweep
                          --study "${study}" --date 2026-12-25
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(printed_${call} "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "record_runs.py (${call} call): exit ${rc}\n${out}${err}")
  endif()
endforeach()
file(READ ${record} text)
set(expected "run,study,recorded,material,hardness_HRC,load_N,speed_m_s,seed,mass_scale,dt_factor,wear_rate,wear_rate_u_stat,run_in_settled,worn_sites,sand_damage_pct
study-mass_scale-125_seed-6,study.toml (with seed = [6; 7]),2026-12-25,Al6061,21,100,2.39,6,125,1,0.103021,0.0164288,no,970,38.0556
study-mass_scale-125_seed-7,study.toml (with seed = [6; 7]),2026-12-25,Al6061,21,100,2.39,7,125,1,0.124721,0.0194342,yes,1046,32.2222
")
if(NOT text STREQUAL expected)
  message(FATAL_ERROR "record_runs.py wrote\n${text}\nexpected\n${expected}")
endif()
if(NOT printed_first MATCHES "2 runs added" OR NOT printed_second MATCHES "0 runs added")
  message(FATAL_ERROR "record_runs.py printed\n${printed_first}\nthen\n${printed_second}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${record}
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "\\| 125 \\| 6, 7 \\| 0.103, 0.125 \\| 0.114 \\|[^\n]*\\| 1 \\|")
  message(FATAL_ERROR "mass_scale_rule.py on the record: exit ${rc}\n${table}${err}")
endif()
# Errors: a record of other columns, a folder without sweep.csv; neither writes anything.
file(WRITE ${OUT}/other.csv "run,rate\nx,1\n")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/record_runs.py ${OUT}/other.csv ${OUT}/sweep
                        --study s.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
file(READ ${OUT}/other.csv other)
if(rc EQUAL 0 OR NOT err MATCHES "other.csv: columns" OR NOT other STREQUAL "run,rate\nx,1\n")
  message(FATAL_ERROR "a record of other columns: exit ${rc}, ${err}, left ${other}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/record_runs.py ${OUT}/new.csv ${OUT}
                        --study s.toml RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "sweep.csv does not exist" OR EXISTS ${OUT}/new.csv)
  message(FATAL_ERROR "a folder without sweep.csv: exit ${rc}, ${err}")
endif()
