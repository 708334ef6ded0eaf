# Writers: VTK files for ParaView, CSV for spreadsheets, atomic file replacement.
add_library(msdm_reports
  src/atomic_file.cpp
  src/lattice_vtu.cpp
  src/field_report.cpp
  src/frame_vtu.cpp
  src/vtu_schema.cpp
  src/vtu_check.cpp
  src/charts.cpp
  src/verdict_grid.cpp
  src/output_folder.cpp
  src/display_check.cpp
  src/json_schema.cpp
  src/summary_header.cpp
)
target_include_directories(msdm_reports PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(msdm_reports
  PUBLIC msdm_core nlohmann_json::nlohmann_json
  PRIVATE ${MSDM_VTK_TARGETS} X11::X11 fmt::fmt msdm_build_flags)
# VTK's object factories (OpenGL2 rendering, FreeType text) register through autoinit.
vtk_module_autoinit(TARGETS msdm_reports MODULES ${MSDM_VTK_TARGETS})

add_subdirectory(tests)
