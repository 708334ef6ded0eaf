# The MSDM engine: a library that knows nothing of VTK or deal.II, and the `msdm` tool.
add_library(msdm_core
  src/input_error.cpp
  src/parallel.cpp
  src/stencil.cpp
  src/lattice.cpp
  src/bond_kernels.cpp
  src/forces.cpp
  src/integrator.cpp
  src/relaxation.cpp
  src/strain.cpp
  src/calibration.cpp
  src/toml_reader.cpp
  src/case_spec.cpp
  src/pressed_sand.cpp
)
target_include_directories(msdm_core PUBLIC include)
target_compile_definitions(msdm_core PUBLIC MSDM_VERSION="${PROJECT_VERSION}")
target_link_libraries(msdm_core
  PUBLIC tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX Eigen3::Eigen fmt::fmt
  PRIVATE msdm_build_flags)

add_executable(msdm tools/msdm_main.cpp tools/run_pressed_sand.cpp tools/terminal_progress.cpp)
target_link_libraries(msdm PRIVATE msdm_core msdm_reports CLI11::CLI11 msdm_build_flags)

add_subdirectory(tests)
