# The MSDM engine: a library that knows nothing of VTK or deal.II, and the `msdm` tool.
add_library(msdm_core
  src/input_error.cpp
  src/parallel.cpp
  src/stencil.cpp
  src/lattice.cpp
  src/absorbing_layer.cpp
  src/bond_kernels.cpp
  src/forces.cpp
  src/integrator.cpp
  src/relaxation.cpp
  src/strain.cpp
  src/calibration.cpp
  src/toml_reader.cpp
  src/case_spec.cpp
  src/pressed_sand.cpp
  src/g65_case.cpp
  src/wear.cpp
  src/abrasion.cpp
  src/microstructure.cpp
  src/thesis_code.cpp
  src/memory_budget.cpp
  src/wear_rate.cpp
  src/data_dir.cpp
  src/wheel_load.cpp
  src/tool_exit.cpp
)
target_include_directories(msdm_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The build tree's tools find the shipped inputs in the source tree (msdm/data_dir.hpp).
set_source_files_properties(src/data_dir.cpp PROPERTIES
  COMPILE_DEFINITIONS MSDM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The version every tool prints (--version) and every summary.json records, with the commit
# checked out ("unknown" outside a git checkout), as 0.1.0+<commit>. A commit or checkout
# changes the files below, which makes the next build re-run this and relink: a build tree
# configured once does not stamp later runs with an old commit.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE MSDM_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR NOT MSDM_COMMIT)
  set(MSDM_COMMIT "unknown")
else()
  execute_process(COMMAND git rev-parse --absolute-git-dir WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE git_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND git symbolic-ref -q HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE head_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  foreach(f HEAD ${head_ref} packed-refs)
    if(git_dir AND EXISTS ${git_dir}/${f})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/${f})
    endif()
  endforeach()
endif()
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
target_sources(msdm_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
target_link_libraries(msdm_core
  PUBLIC tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX Eigen3::Eigen fmt::fmt GSL::gsl
  PRIVATE msdm_build_flags)

add_subdirectory(tests)
