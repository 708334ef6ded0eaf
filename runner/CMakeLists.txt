# Runs: a case file in, a run folder out. Sits between the engine (msdm_core) with its writers
# (msdm_reports) and the tools; the only code that writes or reads a run folder and sweep.csv.
add_library(msdm_runner src/run_pressed_sand.cpp src/run_g65.cpp src/run_thesis_code.cpp
            src/terminal_progress.cpp src/run_log.cpp src/sweep_table.cpp src/run_record.cpp
            src/run_tables.cpp src/sites_table.cpp src/output_schema.cpp src/summary_schema.cpp)
target_include_directories(msdm_runner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE src)
target_link_libraries(msdm_runner
  PUBLIC msdm_core msdm_reports nlohmann_json::nlohmann_json
  PRIVATE MPI::MPI_CXX msdm_build_flags)

# The msdm tool: run, check, calibrate, schema; a thin main over this library.
add_executable(msdm tools/msdm_main.cpp tools/msdm_commands.cpp)
target_link_libraries(msdm PRIVATE msdm_runner CLI11::CLI11 MPI::MPI_CXX msdm_build_flags)
# Built as build/msdm/msdm, the path every command in the docs uses.
set_target_properties(msdm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/msdm)

add_subdirectory(tests)
