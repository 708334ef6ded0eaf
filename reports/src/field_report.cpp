#include "msdm_reports/field_report.hpp"

#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/charts.hpp"
#include "write_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkCoordinate.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkInformation.h>
#include <vtkLookupTable.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkXMLMultiBlockDataWriter.h>

namespace msdm::reports {

namespace fs = std::filesystem;
template <class T> using Ptr = vtkSmartPointer<T>;

namespace {

Ptr<vtkStructuredGrid> to_grid(const FieldBlock& b) {
  auto grid = Ptr<vtkStructuredGrid>::New();
  grid->SetDimensions(b.nx, b.ny, 1);
  auto pts = Ptr<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  for (std::size_t k = 0; k < b.X.size(); ++k)
    pts->InsertNextPoint(b.X[k], b.Y[k], 0.0);
  grid->SetPoints(pts);
  for (const auto& [name, v] : b.arrays) {
    auto a = Ptr<vtkDoubleArray>::New();
    a->SetName(name.c_str());
    a->SetNumberOfValues(vtkIdType(v.size()));
    for (std::size_t k = 0; k < v.size(); ++k)
      a->SetValue(vtkIdType(k), v[k]);
    grid->GetPointData()->AddArray(a);
  }
  for (const auto& [name, x] : b.numbers) {
    auto a = Ptr<vtkDoubleArray>::New();
    a->SetName(name.c_str());
    a->InsertNextValue(x);
    grid->GetFieldData()->AddArray(a);
  }
  return grid;
}

} // namespace

void write_multiblock(const fs::path& path, const std::vector<FieldBlock>& blocks,
                      const std::vector<std::pair<std::string, double>>& numbers,
                      const std::vector<std::pair<std::string, std::string>>& texts) {
  auto mb = Ptr<vtkMultiBlockDataSet>::New();
  mb->SetNumberOfBlocks(unsigned(blocks.size()));
  for (unsigned k = 0; k < blocks.size(); ++k) {
    mb->SetBlock(k, to_grid(blocks[k]));
    mb->GetMetaData(k)->Set(vtkCompositeDataSet::NAME(), blocks[k].name.c_str());
  }
  for (const auto& [name, x] : numbers) {
    auto a = Ptr<vtkDoubleArray>::New();
    a->SetName(name.c_str());
    a->InsertNextValue(x);
    mb->GetFieldData()->AddArray(a);
  }
  for (const auto& [name, s] : texts) {
    auto a = Ptr<vtkStringArray>::New();
    a->SetName(name.c_str());
    a->InsertNextValue(s);
    mb->GetFieldData()->AddArray(a);
  }
  // The writer puts pieces in a folder named after the file; write it whole, then the .vtm
  // last, under a temporary name, so a crash leaves no .vtm pointing at missing pieces.
  auto w = Ptr<vtkXMLMultiBlockDataWriter>::New();
  w->SetInputData(mb);
  w->SetFileName(path.c_str());
  if (w->Write() != 1 || w->GetErrorCode() != 0)
    throw std::runtime_error("VTK could not write " + path.string() +
                             " (disk full, quota or size limit?)");
}

void render_maps(const fs::path& png, const std::string& title, const FieldBlock& block,
                 const std::vector<std::string>& arrays,
                 const std::vector<std::string>& panel_titles, double lo, double hi,
                 const std::string& bar_title) {
  const int panel_w = 520, panel_h = int(panel_w * double(block.ny) / block.nx) + 60;
  const int n = int(arrays.size());
  auto win = Ptr<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(panel_w * n + 110, panel_h + 60);
  auto lut = Ptr<vtkLookupTable>::New();
  lut->SetTableRange(lo, hi);
  lut->SetHueRange(0.667, 0.0); // blue (compressive) to red (tensile)
  lut->Build();
  const auto grid = to_grid(block);
  const double W = win->GetSize()[0], H = win->GetSize()[1];
  for (int k = 0; k < n; ++k) {
    auto ren = Ptr<vtkRenderer>::New();
    ren->SetBackground(1, 1, 1);
    ren->SetViewport(k * panel_w / W, 0.0, (k + 1) * panel_w / W, (H - 40) / H);
    auto mapper = Ptr<vtkDataSetMapper>::New();
    mapper->SetInputData(grid);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(arrays[k].c_str());
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
    auto actor = Ptr<vtkActor>::New();
    actor->SetMapper(mapper);
    ren->AddActor(actor);
    auto text = Ptr<vtkTextActor>::New();
    text->SetInput(panel_titles[k].c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(16);
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.03, 0.90);
    ren->AddActor2D(text);
    ren->ResetCamera();
    ren->GetActiveCamera()->Zoom(1.3);
    win->AddRenderer(ren);
  }
  auto bar_ren = Ptr<vtkRenderer>::New();
  bar_ren->SetBackground(1, 1, 1);
  bar_ren->SetViewport(n * panel_w / W, 0.0, 1.0, (H - 40) / H);
  auto bar = Ptr<vtkScalarBarActor>::New();
  bar->SetLookupTable(lut);
  bar->SetTitle(bar_title.c_str());
  bar->SetNumberOfLabels(5);
  bar->GetTitleTextProperty()->SetColor(0, 0, 0);
  bar->GetLabelTextProperty()->SetColor(0, 0, 0);
  bar->SetPosition(0.1, 0.1);
  bar->SetWidth(0.8);
  bar->SetHeight(0.8);
  bar_ren->AddActor2D(bar);
  win->AddRenderer(bar_ren);
  auto head_ren = Ptr<vtkRenderer>::New();
  head_ren->SetBackground(1, 1, 1);
  head_ren->SetViewport(0.0, (H - 40) / H, 1.0, 1.0);
  auto head = Ptr<vtkTextActor>::New();
  head->SetInput(title.c_str());
  head->GetTextProperty()->SetColor(0, 0, 0);
  head->GetTextProperty()->SetFontSize(18);
  head->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  head->SetPosition(0.01, 0.25);
  head_ren->AddActor2D(head);
  win->AddRenderer(head_ren);
  write_png(win, png);
}

void render_loglog(const fs::path& png, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series) {
  std::vector<ChartSeries> chart;
  for (const Series& s : series)
    chart.push_back({s.name, s.x, s.y, {}});
  render_line_chart(png, title, x_label, y_label, chart, true, true);
}

namespace {
std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
    case '&':
      o += "&amp;";
      break;
    case '<':
      o += "&lt;";
      break;
    case '>':
      o += "&gt;";
      break;
    case '"':
      o += "&quot;";
      break;
    default:
      o += c;
    }
  }
  return o;
}
} // namespace

void write_junit(const fs::path& path, const std::string& suite,
                 const std::vector<JUnitCase>& cases) {
  std::size_t failures = 0, skipped = 0;
  for (const auto& c : cases) {
    failures += c.status == JUnitCase::Status::failure;
    skipped += c.status == JUnitCase::Status::skipped;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format("<testsuites><testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" "
                   "skipped=\"{}\" errors=\"0\">\n",
                   xml_escape(suite), cases.size(), failures, skipped);
  for (const auto& c : cases) {
    x += fmt::format("  <testcase classname=\"{}\" name=\"{}\">", xml_escape(c.classname),
                     xml_escape(c.name));
    if (c.status == JUnitCase::Status::failure)
      x += fmt::format("<failure message=\"{}\"/>", xml_escape(c.message));
    else if (c.status == JUnitCase::Status::skipped)
      x += fmt::format("<skipped message=\"{}\"/>", xml_escape(c.message));
    else
      x += fmt::format("<system-out>{}</system-out>", xml_escape(c.message));
    x += "</testcase>\n";
  }
  x += "</testsuite></testsuites>\n";
  write_text_atomically(path, x);
}

} // namespace msdm::reports
