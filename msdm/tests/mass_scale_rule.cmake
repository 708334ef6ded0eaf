# scripts/mass_scale_rule.py on constructed sweeps (issue 14's mass-scale rule): the default is
# the largest scale within its uncertainty of the next smaller, and a scale's uncertainty is
# the larger of its runs' own standard errors and its seeds' scatter.
# 1000: 0.50, 0.52 - far above 250 (0.30, 0.32): the rule does not hold.
# 250 -> 125 (0.22, 0.34, mean 0.28): difference 0.03. The runs' own standard errors (0.005)
# alone would give an uncertainty of 0.005 and fail it; the seeds' scatter at 125 (0.06) lets it
# hold, so 250 is the default only when the scatter is used.
find_program(PYTHON3 python3 REQUIRED)
set(header "run,material,load_N,speed_m_s,seed,mass_scale,wear_rate,wear_rate_u_stat,wear_rate_u_run_in")
file(MAKE_DIRECTORY ${OUT}/a ${OUT}/b ${OUT}/other)
file(WRITE ${OUT}/a/sweep.csv "${header}
r1,Al6061,100,2.39,1,1000,0.50,0.005,0
r2,Al6061,100,2.39,2,1000,0.52,0.005,0
r3,Al6061,100,2.39,1,250,0.30,0.005,0
")
file(WRITE ${OUT}/b/sweep.csv "${header}
r4,Al6061,100,2.39,2,250,0.32,0.005,0
r5,Al6061,100,2.39,1,125,0.22,0.005,0.01
r6,Al6061,100,2.39,2,125,0.34,0.005,0
")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/a ${OUT}/b
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
foreach(expected
    "\\| 250 \\| 1, 2 \\| 0.300, 0.320 \\| 0.310 \\| 0.004 \\| 0.010 \\| 0.010 \\| 0 \\|"
    "\\| 125 \\| 1, 2 \\| 0.220, 0.340 \\| 0.280 \\| 0.004 \\| 0.060 \\| 0.060 \\| 1 \\|"
    "\\| 1000 -> 250 \\| 0.200 \\| [0-9.]+ \\| [0-9.]+ \\| [0-9]+% \\| does not hold \\| - \\|"
    "\\| 250 -> 125 \\| 0.030 \\| 0.061 \\| 0.49 \\| 41% \\| holds \\| - \\|"
    "default: 250 ")
  if(NOT rc EQUAL 0 OR NOT table MATCHES "${expected}")
    message(FATAL_ERROR "mass_scale_rule.py: exit ${rc}, expected '${expected}' in\n${table}${err}")
  endif()
endforeach()
# Seeds in two wear regimes at 125 (0.05 and 0.60, mean 0.325): the difference to 250 (0.015) is
# far below its uncertainty (0.275), but that uncertainty is 173 % of the rate, so the step is
# unresolved and no default is named, where the difference alone would have let 250 hold. An
# empty u_run_in cell in a sweep.csv counts as settled. Seeds that would resolve it: 2 u at n
# seeds per scale is 2 sqrt((0.0002 + 0.15125) / n), at most half of 0.3175 from n = 24.04 on,
# so 25. A step that holds or does not names none.
file(MAKE_DIRECTORY ${OUT}/wide)
file(WRITE ${OUT}/wide/sweep.csv "${header}
r1,Al6061,100,2.39,1,250,0.30,0.005,0
r2,Al6061,100,2.39,2,250,0.32,0.005,0
r3,Al6061,100,2.39,1,125,0.05,0.005,
r4,Al6061,100,2.39,2,125,0.60,0.005,0
")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/wide
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
foreach(expected
    "\\| 125 \\| 1, 2 \\| 0.050, 0.600 \\| 0.325 \\| 0.004 \\| 0.275 \\| 0.275 \\| 0 \\|"
    "\\| 250 -> 125 \\| 0.015 \\| 0.275 \\| 0.05 \\| 173% \\| unresolved \\| 25 \\|"
    "default: none of the measured scales \\(a step unresolved: more seeds needed, about 25 per scale")
  if(NOT rc EQUAL 0 OR NOT table MATCHES "${expected}")
    message(FATAL_ERROR "two regimes: exit ${rc}, expected '${expected}' in\n${table}${err}")
  endif()
endforeach()
# A record of finished runs (a .csv file, cases/g65/studies/records/) reads like a sweep
# folder, beside one; its run_in_settled flag counts the unsettled runs, and unknown ones are
# shown as such. A flag outside yes/no/unknown is an error naming the run.
set(record_header "run,study,material,load_N,speed_m_s,seed,mass_scale,wear_rate,wear_rate_u_stat,run_in_settled")
file(WRITE ${OUT}/record.csv "${record_header}
k1,old.toml,Al6061,100,2.39,1,125,0.22,0.005,no
k2,old.toml,Al6061,100,2.39,2,125,0.34,0.005,unknown
")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/a ${OUT}/record.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
foreach(expected
    "\\| 125 \\| 1, 2 \\| 0.220, 0.340 \\| 0.280 \\| 0.004 \\| 0.060 \\| 0.060 \\| 1 \\(1 unknown\\) \\|"
    "\\| 1000 -> 250 \\|" "\\| 250 -> 125 \\|")
  if(NOT rc EQUAL 0 OR NOT table MATCHES "${expected}")
    message(FATAL_ERROR "a record: exit ${rc}, expected '${expected}' in\n${table}${err}")
  endif()
endforeach()
file(WRITE ${OUT}/bad_record.csv "${record_header}\nk3,old.toml,Al6061,100,2.39,1,125,0.22,0.005,maybe\n")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/bad_record.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "run k3 has neither wear_rate_u_run_in nor run_in_settled \\(yes, no or unknown\\), got 'maybe'")
  message(FATAL_ERROR "a bad flag: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/missing.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "missing.csv does not exist \\(no such record\\)")
  message(FATAL_ERROR "a missing record: exit ${rc}\n${out}${err}")
endif()
# Runs of another point mixed in are refused.
file(WRITE ${OUT}/other/sweep.csv "${header}\nr7,D2,100,2.39,1,250,0.30,0.005,0\n")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py ${OUT}/a ${OUT}/other
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "2 material/load/speed/dt_factor points")
  message(FATAL_ERROR "mixed points: exit ${rc}\n${out}${err}")
endif()
# The same rule under halving dt (--by dt_factor): 1 (0.30, 0.32) -> 0.5 (0.31, 0.37, mean
# 0.34): difference 0.03 within the seeds' scatter at 0.5 (0.03) and 1 (0.01), so the rate is
# invariant; at 0.5 with 0.40, 0.44 (mean 0.42) it is not. Rows of another mass scale are
# refused, and an unknown --by key is an error.
set(dt_header "run,material,load_N,speed_m_s,seed,dt_factor,mass_scale,wear_rate,wear_rate_u_stat,wear_rate_u_run_in")
file(MAKE_DIRECTORY ${OUT}/dt_full ${OUT}/dt_half ${OUT}/dt_far ${OUT}/dt_other)
file(WRITE ${OUT}/dt_full/sweep.csv "${dt_header}
r1,Al6061,100,2.39,1,1,250,0.30,0.005,0
r2,Al6061,100,2.39,2,1,250,0.32,0.005,0
")
file(WRITE ${OUT}/dt_half/sweep.csv "${dt_header}
r3,Al6061,100,2.39,1,0.5,250,0.31,0.005,0
r4,Al6061,100,2.39,2,0.5,250,0.37,0.005,0
r4b,Al6061,100,2.39,3,0.5,250,,,
")
file(WRITE ${OUT}/dt_far/sweep.csv "${dt_header}
r5,Al6061,100,2.39,1,0.5,250,0.40,0.005,0
r6,Al6061,100,2.39,2,0.5,250,0.44,0.005,0
")
file(WRITE ${OUT}/dt_other/sweep.csv "${dt_header}\nr7,Al6061,100,2.39,1,0.5,125,0.30,0.005,0\n")
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py --by dt_factor
                        ${OUT}/dt_full ${OUT}/dt_half
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
foreach(expected
    "\\(1 unfinished run left out\\)"
    "mass scale 250, 4 runs"
    "\\| 0.5 \\| 1, 2 \\| 0.310, 0.370 \\| 0.340 \\| 0.004 \\| 0.030 \\| 0.030 \\| 0 \\|"
    "\\| 1 -> 0.5 \\| 0.030 \\| 0.032 \\| 0.95 \\| 19% \\| holds \\|"
    "invariance under the last halving \\(1 -> 0.5\\): holds")
  if(NOT rc EQUAL 0 OR NOT table MATCHES "${expected}")
    message(FATAL_ERROR "--by dt_factor: exit ${rc}, expected '${expected}' in\n${table}${err}")
  endif()
endforeach()
if(table MATCHES "default:")
  message(FATAL_ERROR "--by dt_factor names a default:\n${table}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py --by dt_factor
                        ${OUT}/dt_full ${OUT}/dt_far
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "invariance under the last halving \\(1 -> 0.5\\): does not hold")
  message(FATAL_ERROR "--by dt_factor, far: exit ${rc}\n${table}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py --by dt_factor
                        ${OUT}/dt_full ${OUT}/dt_other
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "2 material/load/speed/mass_scale points")
  message(FATAL_ERROR "mixed mass scales under --by dt_factor: exit ${rc}\n${out}${err}")
endif()
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py --by seed ${OUT}/dt_full
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--by takes one of mass_scale, dt_factor")
  message(FATAL_ERROR "--by seed: exit ${rc}\n${out}${err}")
endif()
# --only keeps one mass scale's rows of folders that hold others: the same 4 runs as above.
execute_process(COMMAND ${PYTHON3} ${SRC}/scripts/mass_scale_rule.py --by dt_factor
                        --only mass_scale=250 ${OUT}/dt_full ${OUT}/dt_half ${OUT}/dt_other
                RESULT_VARIABLE rc OUTPUT_VARIABLE table ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT table MATCHES "mass scale 250, 4 runs"
   OR NOT table MATCHES "\\(1 -> 0.5\\): holds")
  message(FATAL_ERROR "--only mass_scale=250: exit ${rc}\n${table}${err}")
endif()
