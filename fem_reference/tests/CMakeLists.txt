# FEM verification against analytic answers. Label 'verification'; the heavier refinement
# study is 'slow'. A custom main initialises MPI (deal.II is built with it).
add_executable(msdm_fem_tests test_constitutive.cc test_analytic.cc test_main.cc)
target_link_libraries(msdm_fem_tests PRIVATE msdm_fem GTest::gtest msdm_build_flags)
target_compile_definitions(msdm_fem_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(msdm_fem_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS verification PROCESSORS 1)

# The tool end to end on the shipped case: exit 0, the run folder, force balance; bad input
# exits 2 and writes nothing.
add_test(NAME msdm_fem_cli
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:msdm-fem> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fem.cmake)
set_tests_properties(msdm_fem_cli PROPERTIES LABELS unit)
