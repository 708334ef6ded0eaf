#pragma once
// One place that grabs a VTK render window into a PNG, atomically.

#include "msdm_reports/atomic_file.hpp"

#include <filesystem>
#include <stdexcept>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkWindowToImageFilter.h>

namespace msdm::reports {

inline void write_png(vtkRenderWindow* win, const std::filesystem::path& png) {
  win->Render();
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(win);
  grab->ReadFrontBufferOff();
  grab->Update();
  write_atomically(png, [&](const std::filesystem::path& tmp) {
    auto w = vtkSmartPointer<vtkPNGWriter>::New();
    w->SetFileName(tmp.c_str());
    w->SetInputConnection(grab->GetOutputPort());
    w->Write();
    check_written(tmp, png, w->GetErrorCode());
  });
}

} // namespace msdm::reports
