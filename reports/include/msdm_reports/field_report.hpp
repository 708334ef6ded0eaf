#pragma once
// Writers for accuracy reports: a VTK multiblock (.vtm) of fields on lattice sites with the
// metrics as field data, PNG figures rendered with VTK, and JUnit XML for CI.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace msdm::reports {

// Values on an nx x ny grid of sites (row by row, i fastest) with named point arrays and
// named numbers (field data).
struct FieldBlock {
  std::string name;
  int nx = 0, ny = 0;
  std::vector<double> X, Y;
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  std::vector<std::pair<std::string, double>> numbers;
};

// Writes path (.vtm) and its pieces in a folder beside it; the root carries 'numbers' and
// 'texts' as field data.
void write_multiblock(const std::filesystem::path& path, const std::vector<FieldBlock>& blocks,
                      const std::vector<std::pair<std::string, double>>& numbers,
                      const std::vector<std::pair<std::string, std::string>>& texts);

// Whether VTK can render here (an X display is set); 'why' says what is missing.
// An unset DISPLAY is a headless machine (pictures skipped with a note); a DISPLAY that is set
// but cannot be opened is a broken environment: the tools write everything else and exit 1.
bool can_render(std::string& why);
bool display_is_broken();

// Side-by-side colour maps of the named arrays of 'block', one colour scale [lo, hi] and one
// colour bar, with a title above each panel.
void render_maps(const std::filesystem::path& png, const std::string& title,
                 const FieldBlock& block, const std::vector<std::string>& arrays,
                 const std::vector<std::string>& panel_titles, double lo, double hi,
                 const std::string& bar_title);

struct Series {
  std::string name;
  std::vector<double> x, y;
};
// A log-log line chart with markers.
void render_loglog(const std::filesystem::path& png, const std::string& title,
                   const std::string& x_label, const std::string& y_label,
                   const std::vector<Series>& series);

struct JUnitCase {
  std::string classname, name;
  enum class Status { pass, failure, skipped } status = Status::pass;
  std::string message;
};
void write_junit(const std::filesystem::path& path, const std::string& suite,
                 const std::vector<JUnitCase>& cases);

} // namespace msdm::reports
