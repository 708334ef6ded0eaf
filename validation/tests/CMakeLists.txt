add_executable(msdm_validation_tests test_metrics_gates.cc test_wear_checks.cc
  test_uncertain_verdicts.cc)
target_link_libraries(msdm_validation_tests PRIVATE msdm_validation GTest::gtest GTest::gtest_main
                                                    msdm_build_flags)
target_compile_definitions(msdm_validation_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(msdm_validation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The default validation suite with its gates (label 'validation', part of `make test`): the
# tool must exit 0 (no regression gate failed), write its report, and, with a display
# (xvfb-run), non-blank PNG figures.
find_program(XVFB_RUN xvfb-run)
set(launcher)
if(XVFB_RUN)
  set(launcher ${XVFB_RUN} -a)
endif()
add_test(NAME validation_suite
  COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launcher}" -DTOOL=$<TARGET_FILE:msdm-validate>
          -DOUT=${CMAKE_BINARY_DIR}/validation_report -P ${CMAKE_CURRENT_SOURCE_DIR}/run_suite.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_suite PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 1200)

add_test(NAME msdm_validate_cli
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:msdm-validate> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_validate.cmake)
set_tests_properties(msdm_validate_cli PROPERTIES LABELS unit)

# The reduced wear suite (validation/wear_suite_ci.toml) with its gates: exit 0 (no regression),
# a report with every claim, JUnit for CI.
add_test(NAME validation_wear_suite
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:msdm-validate>
          -DOUT=${CMAKE_BINARY_DIR}/validation_wear_report
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_wear_suite.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_wear_suite PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 900)

# The reduced figure set (validation/figures_ci.toml) under xvfb-run: every PNG exists and is
# not blank, every figure has its CSV and its line in figures.md.
add_test(NAME validation_figures
  COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launcher}" -DTOOL=$<TARGET_FILE:msdm-validate>
          -DOUT=${CMAKE_BINARY_DIR}/validation_figures -P ${CMAKE_CURRENT_SOURCE_DIR}/run_figures.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_figures PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 900)

# The reduced ladder (validation/ladder_ci.toml): thesis-code replica -> physical preset.
add_test(NAME validation_ladder
  COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launcher}" -DTOOL=$<TARGET_FILE:msdm-validate>
          -DOUT=${CMAKE_BINARY_DIR}/validation_ladder -P ${CMAKE_CURRENT_SOURCE_DIR}/run_ladder.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_ladder PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 900)

# Generated bad input (validation/tests/bad_inputs.cmake): at least 60 mutated cases, each
# refused by the tools it is given to with exit 2, the key named and nothing written.
add_test(NAME bad_input_generated
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DFEM=$<TARGET_FILE:msdm-fem>
          -DVALIDATE=$<TARGET_FILE:msdm-validate> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad_inputs -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.cmake)
set_tests_properties(bad_input_generated PROPERTIES LABELS unit TIMEOUT 600)

# The full ladder (validation/ladder.toml, 444 runs, about 14 minutes on 2 cores): opt-in
# ('slow', make test-all). Its report must be written whole.
add_test(NAME validation_ladder_full
  COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launcher}" -DTOOL=$<TARGET_FILE:msdm-validate>
          -DOUT=${CMAKE_BINARY_DIR}/validation_ladder_full -DLADDER=validation/ladder.toml -DCLAIMS=9
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_ladder.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_ladder_full PROPERTIES LABELS slow PROCESSORS 2 TIMEOUT 3600)

# Every command in the README's and the docs' code blocks, as written, on reduced inputs
# (validation/tests/doc_commands.cmake).
add_test(NAME doc_commands
  COMMAND ${CMAKE_COMMAND} "-DLAUNCH=${launcher}" -DSRC=${PROJECT_SOURCE_DIR}
          -DBUILD=${CMAKE_BINARY_DIR} -DOUT=${CMAKE_BINARY_DIR}/doc_commands
          -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.cmake)
set_tests_properties(doc_commands PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 1500)
