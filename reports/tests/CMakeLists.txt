# The writers read back: what a ParaView user opens carries what the run counted.
add_executable(msdm_reports_tests test_final_vtu.cpp test_full_disk.cpp test_output_folder.cpp
                                  test_vtu_schema.cpp)
target_link_libraries(msdm_reports_tests PRIVATE msdm_reports msdm_core ${MSDM_VTK_TARGETS}
                                                 GTest::gtest GTest::gtest_main msdm_build_flags)
target_compile_definitions(msdm_reports_tests PRIVATE MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(msdm_reports_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS verification PROCESSORS 2 ENVIRONMENT OMP_NUM_THREADS=2)
