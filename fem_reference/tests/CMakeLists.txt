# FEM verification against analytic answers. Label 'verification'; the heavier refinement
# study is 'slow'. A custom main initialises MPI (deal.II is built with it).
add_executable(msdm_fem_tests test_constitutive.cc test_single_element.cc test_analytic.cc
  test_main.cc)
target_link_libraries(msdm_fem_tests PRIVATE msdm_fem GTest::gtest msdm_build_flags)
target_compile_definitions(msdm_fem_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(msdm_fem_tests DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS verification PROCESSORS 1)

# The tool end to end on the shipped case: exit 0, the run folder, force balance; rubber-wheel
# snapshots; the same under 2 MPI ranks; bad input exits 2 and writes nothing.
add_test(NAME msdm_fem_cli
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:msdm-fem> -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli -DMPIEXEC=${MPIEXEC_EXECUTABLE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fem.cmake)
set_tests_properties(msdm_fem_cli PROPERTIES LABELS unit PROCESSORS 2)

# The parallel solve under two MPI ranks against each rank's own serial solve.
add_executable(msdm_fem_mpi_tests test_parallel.cc test_main.cc)
target_link_libraries(msdm_fem_mpi_tests PRIVATE msdm_fem GTest::gtest msdm_build_flags)
target_compile_definitions(msdm_fem_mpi_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME msdm_fem_mpi
  COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:msdm_fem_mpi_tests>)
set_tests_properties(msdm_fem_mpi PROPERTIES LABELS verification PROCESSORS 2
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
