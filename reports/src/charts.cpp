#include "msdm_reports/charts.hpp"

#include "msdm_reports/atomic_file.hpp"
#include "write_png.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPNGReader.h>
#include <vtkPlot.h>
#include <vtkPointData.h>
#include <vtkProperty.h>
#include <vtkRect.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

namespace msdm::reports {

namespace fs = std::filesystem;
template <class T> using Ptr = vtkSmartPointer<T>;

namespace {

// Two-column table (x, y) for one plot.
Ptr<vtkTable> xy_table(const std::string& x_name, const std::string& y_name,
                       const std::vector<double>& x, const std::vector<double>& y) {
  auto table = Ptr<vtkTable>::New();
  auto xa = Ptr<vtkDoubleArray>::New();
  xa->SetName(x_name.c_str());
  auto ya = Ptr<vtkDoubleArray>::New();
  ya->SetName(y_name.c_str());
  table->AddColumn(xa);
  table->AddColumn(ya);
  table->SetNumberOfRows(vtkIdType(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    table->SetValue(vtkIdType(i), 0, x[i]);
    table->SetValue(vtkIdType(i), 1, y[i]);
  }
  return table;
}

} // namespace

namespace {

// One chart into 'view', filling it or the rectangle 'rect' (pixels, from the lower left).
void add_chart(vtkContextView* view, const vtkRectf* rect, const std::string& title,
               const std::string& x_label, const std::string& y_label,
               const std::vector<ChartSeries>& series, bool log_x, bool log_y,
               LegendAt legend = LegendAt::top_right) {
  auto chart = Ptr<vtkChartXY>::New();
  view->GetScene()->AddItem(chart);
  if (rect) {
    chart->SetAutoSize(false);
    chart->SetSize(*rect);
  }
  chart->SetTitle(title);
  chart->SetShowLegend(true);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(x_label);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(y_label);
  chart->GetAxis(vtkAxis::BOTTOM)->SetLogScale(log_x);
  chart->GetAxis(vtkAxis::LEFT)->SetLogScale(log_y);
  // Ranges from the data and the error bars, with a margin, the y axis from 0 when all is >= 0.
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  for (const ChartSeries& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double e = i < s.sd.size() ? s.sd[i] : 0.0;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i] - e);
      yhi = std::max(yhi, s.y[i] + e);
    }
  if (!(xhi > xlo)) {
    xlo -= 1.0;
    xhi += 1.0;
  }
  if (ylo >= 0.0 && !log_y)
    ylo = 0.0;
  if (!(yhi > ylo))
    yhi = ylo + 1.0;
  const double dx = xhi - xlo, dy = yhi - ylo;
  chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  if (log_x)
    chart->GetAxis(vtkAxis::BOTTOM)->SetRange(xlo / 1.3, xhi * 1.3);
  else
    chart->GetAxis(vtkAxis::BOTTOM)->SetRange(xlo - 0.05 * dx, xhi + 0.05 * dx);
  chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  // Fixed ranges with a margin: the automatic range of a log axis can clip the end points.
  if (log_y)
    chart->GetAxis(vtkAxis::LEFT)->SetRange(ylo / 1.5, yhi * 1.5);
  else
    chart->GetAxis(vtkAxis::LEFT)->SetRange(ylo, yhi + 0.08 * dy);
  chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  chart->GetLegend()->SetVerticalAlignment(legend == LegendAt::top_right ? vtkChartLegend::TOP
                                                                         : vtkChartLegend::BOTTOM);
  const unsigned char colours[6][3] = {{31, 119, 180}, {214, 39, 40},   {44, 160, 44},
                                       {0, 0, 0},      {148, 103, 189}, {255, 127, 14}};
  for (std::size_t k = 0; k < series.size(); ++k) {
    const ChartSeries& s = series[k];
    const auto* c = colours[k % 6];
    auto table = xy_table(x_label, s.name, s.x, s.y);
    vtkPlot* line = chart->AddPlot(vtkChart::LINE);
    line->SetInputData(table, 0, 1);
    line->SetColor(c[0], c[1], c[2], 255);
    line->SetWidth(2.0);
    vtkPlot* pts = chart->AddPlot(vtkChart::POINTS);
    pts->SetInputData(table, 0, 1);
    pts->SetColor(c[0], c[1], c[2], 255);
    pts->SetLegendVisibility(false);
    // Error bars: one vertical segment per point (VTK 9.1's charts have no error bars).
    for (std::size_t i = 0; i < s.x.size() && i < s.sd.size(); ++i) {
      if (!(s.sd[i] > 0.0))
        continue;
      auto bar =
          xy_table(x_label, s.name + " sd", {s.x[i], s.x[i]}, {s.y[i] - s.sd[i], s.y[i] + s.sd[i]});
      vtkPlot* seg = chart->AddPlot(vtkChart::LINE);
      seg->SetInputData(bar, 0, 1);
      seg->SetColor(c[0], c[1], c[2], 255);
      seg->SetWidth(1.5);
      seg->SetLegendVisibility(false);
    }
  }
}

} // namespace

void render_line_chart(const fs::path& png, const std::string& title, const std::string& x_label,
                       const std::string& y_label, const std::vector<ChartSeries>& series,
                       bool log_x, bool log_y, LegendAt legend) {
  auto view = Ptr<vtkContextView>::New();
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(760, 520);
  add_chart(view, nullptr, title, x_label, y_label, series, log_x, log_y, legend);
  write_png(view->GetRenderWindow(), png);
}

void render_chart_panels(const fs::path& png, const std::string& title,
                         const std::vector<ChartPanel>& panels) {
  const int w = 620, h = 500, top = 44;
  const int n = int(panels.size());
  auto view = Ptr<vtkContextView>::New();
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(w * n, h + top);
  for (int k = 0; k < n; ++k) {
    const ChartPanel& p = panels[std::size_t(k)];
    const vtkRectf rect(float(k * w), 0.0f, float(w), float(h));
    add_chart(view, &rect, p.title, p.x_label, p.y_label, p.series, p.log_x, p.log_y);
  }
  auto text = Ptr<vtkTextActor>::New();
  text->SetInput(title.c_str());
  text->GetTextProperty()->SetFontSize(20);
  text->GetTextProperty()->SetBold(true);
  text->GetTextProperty()->SetColor(0, 0, 0);
  text->GetTextProperty()->SetJustificationToCentered();
  text->SetDisplayPosition(w * n / 2, h + 12);
  view->GetRenderer()->AddActor2D(text);
  write_png(view->GetRenderWindow(), png);
}

void render_frame_strip(const fs::path& png, const std::string& title,
                        const std::vector<fs::path>& frames,
                        const std::vector<std::string>& captions) {
  if (frames.empty())
    throw std::invalid_argument("render_frame_strip: no frames");
  // Frames stacked top to bottom, each a wide panel on the top band of the specimen, where the
  // grain slides; sites drawn as dots (bond lines at this size only make moire).
  const int panel_w = 1100, panel_h = 230, head = 40, caption_h = 24;
  const int n = int(frames.size());
  auto win = Ptr<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(panel_w, panel_h * n + head);
  const double H = panel_h * n + head;
  auto lut = Ptr<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(2);
  lut->SetTableRange(0, 1);
  lut->SetTableValue(0, 0.45, 0.47, 0.52, 1.0); // the specimen (body 0)
  lut->SetTableValue(1, 0.90, 0.55, 0.05, 1.0); // sand grains (bodies 1, 2, ...)
  lut->Build();
  // One camera for every panel, from the first frame, so the panels compare.
  Ptr<vtkCamera> camera;
  for (int k = 0; k < n; ++k) {
    auto reader = Ptr<vtkXMLUnstructuredGridReader>::New();
    reader->SetFileName(frames[std::size_t(k)].c_str());
    reader->Update();
    vtkUnstructuredGrid* g = reader->GetOutput();
    if (g->GetNumberOfPoints() == 0)
      throw std::runtime_error("no sites in frame " + frames[std::size_t(k)].string());
    auto ren = Ptr<vtkRenderer>::New();
    ren->SetBackground(1, 1, 1);
    // The caption gets a band of its own above the panel, never over the lattice.
    ren->SetViewport(0.0, (n - 1 - k) * panel_h / H, 1.0, ((n - k) * panel_h - caption_h) / H);
    auto caption_ren = Ptr<vtkRenderer>::New();
    caption_ren->SetBackground(1, 1, 1);
    caption_ren->SetViewport(0.0, ((n - k) * panel_h - caption_h) / H, 1.0, (n - k) * panel_h / H);
    win->AddRenderer(caption_ren);
    auto mapper = Ptr<vtkDataSetMapper>::New();
    mapper->SetInputData(g);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray("body");
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
    auto actor = Ptr<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetRepresentationToPoints();
    actor->GetProperty()->SetPointSize(5.0f);
    ren->AddActor(actor);
    auto text = Ptr<vtkTextActor>::New();
    text->SetInput(captions[std::size_t(k)].c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(14);
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.01, 0.15);
    caption_ren->AddActor2D(text);
    if (!camera) {
      // The specimen's width fills the panel; the view shows the band below its top.
      double b[6];
      g->GetBounds(b);
      const double width = b[1] - b[0];
      const double half_h = 0.5 * width * double(panel_h - caption_h) / double(panel_w) * 1.04;
      const double top = b[3];
      camera = Ptr<vtkCamera>::New();
      camera->ParallelProjectionOn();
      camera->SetFocalPoint(0.5 * (b[0] + b[1]), top - 0.7 * half_h, 0.0);
      camera->SetPosition(0.5 * (b[0] + b[1]), top - 0.7 * half_h, 1.0);
      camera->SetViewUp(0, 1, 0);
      camera->SetParallelScale(half_h);
    }
    ren->SetActiveCamera(camera);
    win->AddRenderer(ren);
  }
  auto head_ren = Ptr<vtkRenderer>::New();
  head_ren->SetBackground(1, 1, 1);
  head_ren->SetViewport(0.0, n * panel_h / H, 1.0, 1.0);
  auto text = Ptr<vtkTextActor>::New();
  text->SetInput(title.c_str());
  text->GetTextProperty()->SetColor(0, 0, 0);
  text->GetTextProperty()->SetFontSize(18);
  text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  text->SetPosition(0.01, 0.25);
  head_ren->AddActor2D(text);
  win->AddRenderer(head_ren);
  write_png(win, png);
}

double png_ink_fraction(const fs::path& png) {
  auto reader = Ptr<vtkPNGReader>::New();
  if (!fs::exists(png) || !reader->CanReadFile(png.c_str()))
    throw std::runtime_error("not a readable PNG: " + png.string());
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  vtkDataArray* px = img->GetPointData()->GetScalars();
  if (!px || px->GetNumberOfTuples() == 0)
    throw std::runtime_error("no pixels in " + png.string());
  const int nc = px->GetNumberOfComponents();
  std::map<std::uint32_t, std::size_t> count;
  for (vtkIdType i = 0; i < px->GetNumberOfTuples(); ++i) {
    std::uint32_t key = 0;
    for (int c = 0; c < std::min(nc, 3); ++c)
      key = key * 256u + std::uint32_t(px->GetComponent(i, c));
    ++count[key];
  }
  std::size_t most = 0;
  for (const auto& [k, v] : count)
    most = std::max(most, v);
  return 1.0 - double(most) / double(px->GetNumberOfTuples());
}

} // namespace msdm::reports
