# Writers: VTK files for ParaView, CSV for spreadsheets, atomic file replacement.
add_library(msdm_reports
  src/atomic_file.cpp
  src/lattice_vtu.cpp
  src/site_csv.cpp
)
target_include_directories(msdm_reports PUBLIC include)
target_link_libraries(msdm_reports
  PUBLIC msdm_core
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML fmt::fmt msdm_build_flags)
