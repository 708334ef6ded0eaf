add_executable(msdm_runner_tests test_sweep_table.cpp test_summary_schema.cpp test_run_record.cpp)
target_link_libraries(msdm_runner_tests PRIVATE msdm_runner GTest::gtest GTest::gtest_main
                                              msdm_build_flags)
target_compile_definitions(msdm_runner_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(msdm_runner_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The layering of the folders (docs/architecture.md), checked on the sources.
add_test(NAME source_layers
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(source_layers PROPERTIES LABELS unit)
