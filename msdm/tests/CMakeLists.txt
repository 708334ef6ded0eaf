# Tests by label: 'unit' (fast, one piece), 'verification' (against analytic or exact
# answers), 'slow' (opt-in: make test-all). The default test command runs all but 'slow'.
# Verification tests run OpenMP on both cores; PROCESSORS 2 keeps ctest -j2 from running
# two of them at once (oversubscribed OpenMP spin-waits slow both down many times).
function(msdm_test name label processors)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE msdm_core GTest::gtest GTest::gtest_main msdm_build_flags)
  target_compile_definitions(${name} PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} PROCESSORS ${processors} ENVIRONMENT OMP_NUM_THREADS=${processors})
endfunction()

msdm_test(msdm_unit_tests unit 1
  test_bond_law.cpp
  test_case_errors.cpp
  test_case_dump.cpp
  test_cell_list.cpp
  test_bond_kernels.cpp
)
msdm_test(msdm_thesis_code_tests verification 1
  test_thesis_code.cpp
)
msdm_test(msdm_abrasion_tests verification 2
  test_abrasion.cpp
  test_microstructure.cpp
)
msdm_test(msdm_verification_tests verification 2
  test_patch.cpp
  test_periodic.cpp
  test_surface.cpp
  test_effective_constants.cpp
  test_energy.cpp
  test_absorbing.cpp
  test_pressed_sand.cpp
)

# The tool end to end: exit codes and the run folder.
add_test(NAME msdm_cli_bad_input_exit_code
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_bad -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
add_test(NAME msdm_cli_run_pressed_sand
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_run.cmake)
add_test(NAME msdm_cli_thesis_code
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_thesis_code
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_thesis_code.cmake)
add_test(NAME msdm_cli_g65
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DSRC=${PROJECT_SOURCE_DIR}
          -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_g65
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_g65.cmake)
# scripts/mass_scale_rule.py on constructed sweeps.
add_test(NAME msdm_script_mass_scale_rule
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mass_scale_rule
          -P ${CMAKE_CURRENT_SOURCE_DIR}/mass_scale_rule.cmake)
# scripts/record_runs.py on a constructed sweep.
add_test(NAME msdm_script_record_runs
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/record_runs
          -P ${CMAKE_CURRENT_SOURCE_DIR}/record_runs.cmake)
# scripts/grain_track.py on a one-pass movie run.
add_test(NAME msdm_script_grain_track
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/grain_track
          -P ${CMAKE_CURRENT_SOURCE_DIR}/grain_track.cmake)
set_tests_properties(msdm_cli_bad_input_exit_code msdm_cli_run_pressed_sand
                     msdm_script_mass_scale_rule msdm_script_record_runs msdm_script_grain_track
                     PROPERTIES LABELS unit)
set_tests_properties(msdm_cli_g65 PROPERTIES LABELS unit PROCESSORS 2)
set_tests_properties(msdm_cli_thesis_code PROPERTIES LABELS verification PROCESSORS 2)

# docs/outputs.md's generated tables match the writers' declarations.
add_test(NAME msdm_docs_schema
  COMMAND ${CMAKE_COMMAND} -DMSDM=$<TARGET_FILE:msdm> -DVALIDATE=$<TARGET_FILE:msdm-validate>
          -DFEM=$<TARGET_FILE:msdm-fem>
          -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/docs_schema.cmake)
set_tests_properties(msdm_docs_schema PROPERTIES LABELS unit)

# cmake --install, find_package(msdm) downstream, installed tools from an empty folder.
add_test(NAME msdm_install_downstream
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/install_downstream
          -P ${PROJECT_SOURCE_DIR}/cmake/install_downstream.cmake)
set_tests_properties(msdm_install_downstream PROPERTIES LABELS unit PROCESSORS 2)
