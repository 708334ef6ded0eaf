# The harness: field metrics and gates (plain C++, GSL), the suite driver (the one translation
# unit that sees deal.II, through fem_reference), and the msdm-validate tool.
add_library(msdm_validation src/field_metrics.cpp src/gates.cpp src/rank_stats.cpp
  src/wear_suite.cpp src/strain_suite.cc src/ladder.cpp src/verdict.cpp
  src/claim_verdicts.cpp src/strain_blocks.cpp src/grain_frame.cpp)
target_include_directories(msdm_validation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(msdm_validation PUBLIC msdm_core msdm_fem msdm_runner msdm_reports GSL::gsl
  PRIVATE msdm_build_flags)

add_executable(msdm-validate tools/msdm_validate_main.cc tools/wear_report.cc tools/strain_report.cc
  tools/report_schemas.cc
  tools/figures_report.cc)
target_link_libraries(msdm-validate PRIVATE msdm_validation msdm_reports CLI11::CLI11
                                            msdm_build_flags)

add_subdirectory(tests)
