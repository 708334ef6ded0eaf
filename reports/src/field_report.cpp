#include "msdm_reports/field_report.hpp"

#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/charts.hpp"
#include "write_png.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <vtkAxis.h>
#include <vtkAxisActor2D.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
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
#include <vtkProperty2D.h>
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

const std::vector<double>& array_of(const FieldBlock& b, const std::string& name) {
  for (const auto& [n, v] : b.arrays)
    if (n == name)
      return v;
  throw std::runtime_error("render: the block " + b.name + " has no array " + name);
}
// A categorical field drawn as one square cell per site (centred on it), so a phase map shows
// the sites' own values, not colours interpolated between phases.
Ptr<vtkStructuredGrid> to_site_cells(const FieldBlock& b, const std::string& array) {
  const std::vector<double>* v = &array_of(b, array);
  const double dx = b.nx > 1 ? b.X[1] - b.X[0] : 1.0;
  const double dy = b.ny > 1 ? b.Y[std::size_t(b.nx)] - b.Y[0] : dx;
  auto grid = Ptr<vtkStructuredGrid>::New();
  grid->SetDimensions(b.nx + 1, b.ny + 1, 1);
  auto pts = Ptr<vtkPoints>::New();
  pts->SetDataTypeToDouble();
  for (int j = 0; j <= b.ny; ++j)
    for (int i = 0; i <= b.nx; ++i)
      pts->InsertNextPoint(b.X[0] + (i - 0.5) * dx, b.Y[0] + (j - 0.5) * dy, 0.0);
  grid->SetPoints(pts);
  auto a = Ptr<vtkDoubleArray>::New();
  a->SetName(array.c_str());
  a->SetNumberOfValues(vtkIdType(v->size()));
  for (std::size_t k = 0; k < v->size(); ++k)
    a->SetValue(vtkIdType(k), (*v)[k]);
  grid->GetCellData()->AddArray(a);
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

namespace {

Ptr<vtkLookupTable> make_lut(const MapScale& sc) {
  auto lut = Ptr<vtkLookupTable>::New();
  if (sc.kind == MapScale::Kind::categorical) {
    // Muted grey for the first category (the matrix), strong colours for the others.
    static const double colours[][3] = {
        {0.80, 0.80, 0.80}, {0.70, 0.10, 0.10}, {0.10, 0.30, 0.70}, {0.90, 0.60, 0.00}};
    const int n = int(std::max<std::size_t>(1, sc.categories.size()));
    lut->SetNumberOfTableValues(n);
    lut->SetTableRange(-0.5, n - 0.5);
    for (int i = 0; i < n; ++i) {
      const double* c = colours[i % 4];
      lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
    }
    return lut;
  }
  // Diverging blue - white - red, linear in each half.
  const int n = 255;
  const double hi = sc.hi > 0.0 ? sc.hi : 1.0;
  lut->SetNumberOfTableValues(n);
  lut->SetTableRange(-hi, hi);
  for (int i = 0; i < n; ++i) {
    const double t = double(i) / (n - 1) * 2.0 - 1.0; // -1 .. 1
    const double r = t < 0 ? 1.0 + t * (1.0 - 0.23) : 1.0 - t * (1.0 - 0.70);
    const double g = t < 0 ? 1.0 + t * (1.0 - 0.30) : 1.0 - t * (1.0 - 0.02);
    const double bl = t < 0 ? 1.0 + t * (1.0 - 0.75) : 1.0 - t * (1.0 - 0.15);
    lut->SetTableValue(i, r, g, bl, 1.0);
  }
  // Values beyond the range keep a colour of their own (and a swatch on the bar), so a
  // clipped range never passes for the data's.
  lut->UseAboveRangeColorOn();
  lut->SetAboveRangeColor(0.35, 0.0, 0.05, 1.0);
  lut->UseBelowRangeColorOn();
  lut->SetBelowRangeColor(0.0, 0.05, 0.35, 1.0);
  return lut;
}

} // namespace

namespace {

// Axes in mm along the bottom and left edges of the lattice, placed where the camera draws
// the lattice's corners, with their ticks, labels and titles outside it.
void add_axes_mm(vtkRenderer* ren, vtkStructuredGrid* grid) {
  double bb[6];
  grid->GetBounds(bb);
  auto to_viewport = [&](double x, double y) {
    ren->SetWorldPoint(x, y, 0.0, 1.0);
    ren->WorldToDisplay();
    double d[3];
    ren->GetDisplayPoint(d);
    ren->DisplayToNormalizedDisplay(d[0], d[1]);
    ren->NormalizedDisplayToViewport(d[0], d[1]);
    ren->ViewportToNormalizedViewport(d[0], d[1]);
    return std::array<double, 2>{d[0], d[1]};
  };
  const auto lo = to_viewport(bb[0], bb[2]), hi = to_viewport(bb[1], bb[3]);
  const double gap = 0.025;
  auto axis = [&](std::array<double, 2> a, std::array<double, 2> b, double r0, double r1) {
    auto ax = Ptr<vtkAxisActor2D>::New();
    ax->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    ax->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
    ax->SetPosition(a[0], a[1]);
    ax->SetPosition2(b[0], b[1]);
    ax->SetRange(r0, r1);
    ax->SetNumberOfLabels(4);
    ax->SetLabelFormat("%.2f");
    ax->TitleVisibilityOff();
    ax->SizeFontRelativeToAxisOff();
    ax->GetProperty()->SetColor(0, 0, 0);
    vtkTextProperty* tp = ax->GetLabelTextProperty();
    tp->SetColor(0, 0, 0);
    tp->SetFontSize(12);
    tp->ShadowOff();
    tp->ItalicOff();
    tp->BoldOff();
    ren->AddActor2D(ax);
  };
  auto title = [&](const char* text, double x, double y, int justify, double angle) {
    auto t = Ptr<vtkTextActor>::New();
    t->SetInput(text);
    t->GetTextProperty()->SetColor(0, 0, 0);
    t->GetTextProperty()->SetFontSize(13);
    t->GetTextProperty()->SetJustification(justify);
    t->GetTextProperty()->SetVerticalJustificationToTop();
    t->GetTextProperty()->SetOrientation(angle);
    t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    t->SetPosition(x, y);
    ren->AddActor2D(t);
  };
  // An axis draws its ticks and labels to its right when walked from Position to Position2:
  // the x axis right to left (labels below), the y axis bottom to top (labels left).
  axis({hi[0], lo[1] - 1.8 * gap}, {lo[0], lo[1] - 1.8 * gap}, bb[1] * 1e3, bb[0] * 1e3);
  // The y axis further out than the x axis, so their first labels do not meet at the corner.
  axis({lo[0] - 2 * gap, lo[1]}, {lo[0] - 2 * gap, hi[1]}, bb[2] * 1e3, bb[3] * 1e3);
  title("x (mm)", 0.5 * (lo[0] + hi[0]), lo[1] - 5 * gap, VTK_TEXT_CENTERED, 0.0);
  title("y (mm)", lo[0] - 2 * gap, hi[1] + 2.5 * gap, VTK_TEXT_CENTERED, 0.0);
}

// The categories of a categorical scale as a legend of named colour patches.
void add_category_legend(vtkRenderer* ren, const MapScale& sc, vtkLookupTable* lut) {
  const int n = int(sc.categories.size());
  for (int i = 0; i < n; ++i) {
    double rgb[3];
    lut->GetTableValue(i, rgb);
    auto t = Ptr<vtkTextActor>::New();
    t->SetInput((" " + sc.categories[std::size_t(i)] + " ").c_str());
    vtkTextProperty* tp = t->GetTextProperty();
    tp->SetFontSize(14);
    tp->SetBackgroundColor(rgb);
    tp->SetBackgroundOpacity(1.0);
    const double lum = 0.3 * rgb[0] + 0.59 * rgb[1] + 0.11 * rgb[2];
    tp->SetColor(lum > 0.5 ? 0.0 : 1.0, lum > 0.5 ? 0.0 : 1.0, lum > 0.5 ? 0.0 : 1.0);
    tp->FrameOn();
    tp->SetFrameColor(0, 0, 0);
    t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    t->SetPosition(0.08, 0.75 - 0.12 * i);
    ren->AddActor2D(t);
  }
  auto head = Ptr<vtkTextActor>::New();
  head->SetInput(sc.title.c_str());
  head->GetTextProperty()->SetColor(0, 0, 0);
  head->GetTextProperty()->SetFontSize(14);
  head->GetTextProperty()->BoldOn();
  head->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  head->SetPosition(0.08, 0.87);
  ren->AddActor2D(head);
}

} // namespace

void render_maps(const fs::path& png, const std::string& title, const FieldBlock& block,
                 const std::vector<std::string>& arrays,
                 const std::vector<std::string>& panel_titles, const std::vector<int>& scale_of,
                 const std::vector<MapScale>& scales) {
  const int panel_w = 520, panel_h = int(panel_w * double(block.ny) / block.nx) + 60;
  const int bar_w = 130;
  const int n = int(arrays.size()), nb = int(scales.size());
  auto win = Ptr<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(panel_w * n + bar_w * nb, std::max(panel_h, 300) + 60);
  std::vector<Ptr<vtkLookupTable>> luts;
  for (const MapScale& sc : scales)
    luts.push_back(make_lut(sc));
  const auto grid = to_grid(block);
  const double W = win->GetSize()[0], H = win->GetSize()[1];
  for (int k = 0; k < n; ++k) {
    auto ren = Ptr<vtkRenderer>::New();
    ren->SetBackground(1, 1, 1);
    ren->SetViewport(k * panel_w / W, 0.0, (k + 1) * panel_w / W, (H - 40) / H);
    auto mapper = Ptr<vtkDataSetMapper>::New();
    const MapScale& sc = scales.at(std::size_t(scale_of.at(std::size_t(k))));
    const bool categorical = sc.kind == MapScale::Kind::categorical;
    const auto panel_grid = categorical ? to_site_cells(block, arrays[k]) : grid;
    mapper->SetInputData(panel_grid);
    if (categorical)
      mapper->SetScalarModeToUseCellFieldData();
    else
      mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(arrays[k].c_str());
    mapper->SetLookupTable(luts.at(std::size_t(scale_of.at(std::size_t(k)))));
    mapper->UseLookupTableScalarRangeOn();
    mapper->InterpolateScalarsBeforeMappingOn(); // sharp phase boundaries, exact colours
    mapper->ScalarVisibilityOn();
    auto actor = Ptr<vtkActor>::New();
    actor->SetMapper(mapper);
    ren->AddActor(actor);
    auto text = Ptr<vtkTextActor>::New();
    text->SetInput(panel_titles[k].c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(16);
    text->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    text->SetPosition(0.03, 0.92);
    ren->AddActor2D(text);
    ren->ResetCamera();
    ren->GetActiveCamera()->Zoom(1.2);
    win->AddRenderer(ren);
    add_axes_mm(ren, panel_grid);
  }
  for (int k = 0; k < nb; ++k) {
    auto bar_ren = Ptr<vtkRenderer>::New();
    bar_ren->SetBackground(1, 1, 1);
    bar_ren->SetViewport((n * panel_w + k * bar_w) / W, 0.0, (n * panel_w + (k + 1) * bar_w) / W,
                         (H - 40) / H);
    if (scales[std::size_t(k)].kind == MapScale::Kind::categorical) {
      add_category_legend(bar_ren, scales[std::size_t(k)], luts[std::size_t(k)]);
      win->AddRenderer(bar_ren);
      continue;
    }
    auto bar = Ptr<vtkScalarBarActor>::New();
    bar->SetLookupTable(luts[std::size_t(k)]);
    bar->SetTitle(scales[std::size_t(k)].title.c_str());
    bar->SetNumberOfLabels(5);
    bar->SetLabelFormat("%-#8.2g");
    bar->GetTitleTextProperty()->SetColor(0, 0, 0);
    bar->GetTitleTextProperty()->SetFontSize(12);
    bar->GetLabelTextProperty()->SetColor(0, 0, 0);
    bar->DrawAboveRangeSwatchOn();
    bar->DrawBelowRangeSwatchOn();
    bar->SetPosition(0.05, 0.04);
    bar->SetWidth(0.9);
    bar->SetHeight(0.72);
    bar_ren->AddActor2D(bar);
    win->AddRenderer(bar_ren);
  }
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

namespace {
double abs_percentile(std::vector<double> v, double q) {
  for (double& x : v)
    x = std::abs(x);
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty())
    return 1.0;
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1))];
}
} // namespace

void render_strain_comparison(const fs::path& png, const std::string& title,
                              const FieldBlock& block) {
  std::vector<double> both = array_of(block, "tr_eps_msdm");
  const std::vector<double>& fem = array_of(block, "tr_eps_fem");
  both.insert(both.end(), fem.begin(), fem.end());
  MapScale fields, diff;
  fields.hi = abs_percentile(both, 0.99);
  fields.title = "tr(eps)\nends: beyond\n99th percentile";
  diff.hi = abs_percentile(array_of(block, "difference"), 0.99);
  diff.title = "MSDM - FEM\nends: beyond\n99th percentile";
  render_maps(png, title, block, {"tr_eps_msdm", "tr_eps_fem", "difference"},
              {"MSDM tr(eps)", "FEM tr(eps)", "MSDM - FEM"}, {0, 0, 1}, {fields, diff});
}

void render_loglog(const fs::path& png, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<Series>& series) {
  std::vector<ChartSeries> chart;
  for (const Series& s : series)
    chart.push_back({s.name, s.x, s.y, {}});
  render_line_chart(png, title, x_label, y_label, chart, true, true, LegendAt::bottom_right);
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
