#pragma once
// One place that writes a VTK unstructured grid (.vtu, raw appended data) atomically.

#include "msdm_reports/atomic_file.hpp"

#include <filesystem>
#include <stdexcept>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace msdm::reports {

inline void write_grid(const std::filesystem::path& path, vtkUnstructuredGrid* grid) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    if (writer->Write() != 1)
      throw std::runtime_error("VTK could not write " + tmp.string());
    check_written(tmp, path, writer->GetErrorCode());
  });
}

} // namespace msdm::reports
