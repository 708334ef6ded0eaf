#include "msdm_reports/charts.hpp"
#include "write_png.hpp"

#include <algorithm>
#include <vtkActor2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

namespace msdm::reports {

namespace {
template <class T> using Ptr = vtkSmartPointer<T>;

Ptr<vtkTextActor> label(const std::string& s, double x, double y, int size, int hjust, int vjust,
                        bool bold = false) {
  auto t = Ptr<vtkTextActor>::New();
  t->SetInput(s.c_str());
  t->SetDisplayPosition(int(x), int(y));
  vtkTextProperty* p = t->GetTextProperty();
  p->SetFontSize(size);
  p->SetColor(0.1, 0.1, 0.1);
  p->SetBold(bold);
  p->SetJustification(hjust);
  p->SetVerticalJustification(vjust);
  return t;
}
} // namespace

void render_verdict_grid(const std::filesystem::path& png, const std::string& title,
                         const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                         const std::vector<std::vector<int>>& verdict,
                         const std::vector<std::vector<std::string>>& text) {
  // Layout in pixels: row labels on the left, column labels above the cells, legend below.
  std::size_t longest = 0;
  for (const std::string& r : rows)
    longest = std::max(longest, r.size());
  const double label_w = 40.0 + 7.5 * double(longest), cell_w = 92.0, cell_h = 26.0;
  const double top = 90.0, bottom = 70.0;
  const int W = int(std::max(label_w + cell_w * double(cols.size()) + 20.0, label_w + 540.0));
  const int H = int(top + cell_h * double(rows.size()) + bottom);
  static const unsigned char colour[4][3] = {
      {222, 91, 73}, {92, 178, 92}, {240, 190, 70}, {190, 190, 190}};

  auto points = Ptr<vtkPoints>::New();
  auto quads = Ptr<vtkCellArray>::New();
  auto rgb = Ptr<vtkUnsignedCharArray>::New();
  rgb->SetNumberOfComponents(3);
  auto cell = [&](double x0, double y0, double w, double h, int v) {
    const vtkIdType b = points->GetNumberOfPoints();
    points->InsertNextPoint(x0, y0, 0);
    points->InsertNextPoint(x0 + w, y0, 0);
    points->InsertNextPoint(x0 + w, y0 + h, 0);
    points->InsertNextPoint(x0, y0 + h, 0);
    const vtkIdType ids[4] = {b, b + 1, b + 2, b + 3};
    quads->InsertNextCell(4, ids);
    rgb->InsertNextTypedTuple(colour[std::clamp(v, 0, 3)]);
  };
  auto renderer = Ptr<vtkRenderer>::New();
  renderer->SetBackground(1, 1, 1);
  // The cells first: 2D actors are drawn in the order they are added, text on top.
  auto poly = Ptr<vtkPolyData>::New();
  auto mapper = Ptr<vtkPolyDataMapper2D>::New();
  mapper->SetInputData(poly);
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarModeToUseCellData();
  auto actor = Ptr<vtkActor2D>::New();
  actor->SetMapper(mapper);
  renderer->AddActor2D(actor);
  renderer->AddActor2D(label(title, W / 2.0, H - 14.0, 16, 1, 2, true));
  for (std::size_t c = 0; c < cols.size(); ++c)
    renderer->AddActor2D(
        label(cols[c], label_w + cell_w * (double(c) + 0.5), H - top + 8.0, 12, 1, 0, true));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y0 = H - top - cell_h * double(r + 1);
    renderer->AddActor2D(label(rows[r], label_w - 8.0, y0 + cell_h / 2, 12, 2, 1));
    for (std::size_t c = 0; c < cols.size(); ++c) {
      cell(label_w + cell_w * double(c) + 1, y0 + 1, cell_w - 2, cell_h - 2, verdict[r][c]);
      if (r < text.size() && c < text[r].size())
        renderer->AddActor2D(
            label(text[r][c], label_w + cell_w * (double(c) + 0.5), y0 + cell_h / 2, 11, 1, 1));
    }
  }
  const char* names[4] = {"does not hold", "holds", "unresolved", "untestable"};
  for (int v = 0; v < 4; ++v) {
    const double x0 = label_w + 130.0 * v;
    cell(x0, 22.0, 18.0, 18.0, v);
    renderer->AddActor2D(label(names[v], x0 + 24.0, 31.0, 12, 0, 1));
  }
  poly->SetPoints(points);
  poly->SetPolys(quads);
  poly->GetCellData()->SetScalars(rgb);

  auto win = Ptr<vtkRenderWindow>::New();
  win->SetOffScreenRendering(1);
  win->SetSize(W, H);
  win->AddRenderer(renderer);
  write_png(win, png);
}

} // namespace msdm::reports
