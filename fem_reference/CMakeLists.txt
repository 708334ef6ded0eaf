# The deal.II reference: a library (few translation units: deal.II compiles slowly) and the
# msdm-fem tool. It depends on msdm's case-spec module only. deal.II's own setup macro uses the
# plain target_link_libraries signature, which cannot be mixed with keywords, so its include
# directories, definitions and library are attached here directly.
add_library(msdm_fem src/contact_problem.cc src/top_loading.cc src/case_setup.cc
                     src/fem_vtu_arrays.cc)
target_include_directories(msdm_fem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(msdm_fem SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(msdm_fem PUBLIC ${DEAL_II_USER_DEFINITIONS})
target_link_libraries(msdm_fem PUBLIC ${DEAL_II_TARGET_RELEASE} msdm_core msdm_reports
                      PRIVATE msdm_build_flags)

add_executable(msdm-fem tools/msdm_fem_main.cc tools/fem_runs.cc tools/fem_outputs.cc)
target_link_libraries(msdm-fem PRIVATE msdm_fem msdm_reports CLI11::CLI11 msdm_build_flags)

add_subdirectory(tests)
