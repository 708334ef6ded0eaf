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
// Whether the pictures were asked for (DISPLAY is set) but could not be made, from the answer
// can_render() gave the caller before it drew. Not a second connection: an X server can refuse
// one after the pictures were made (seen once in CI under load), which is no broken display.
bool display_is_broken(bool could_render);

// A colour scale of a map: diverging (blue below zero, white at zero, red above, symmetric
// about zero over [-hi, hi]: tr(eps) is compressive or tensile) or categorical (one colour per
// integer value 0..n-1, named in the bar).
struct MapScale {
  enum class Kind { diverging, categorical };
  Kind kind = Kind::diverging;
  double hi = 1.0; // diverging: the range is [-hi, hi]
  std::string title;
  std::vector<std::string> categories; // categorical: the names of 0, 1, ...
};

// Side-by-side colour maps of the named arrays of 'block', a title above each panel; panel k
// uses scales[scale_of[k]], and each scale has its own colour bar at the right.
void render_maps(const std::filesystem::path& png, const std::string& title,
                 const FieldBlock& block, const std::vector<std::string>& arrays,
                 const std::vector<std::string>& panel_titles, const std::vector<int>& scale_of,
                 const std::vector<MapScale>& scales);

// MSDM, FEM and their difference (arrays tr_eps_msdm, tr_eps_fem, difference): the two fields
// on one diverging scale (the 99th percentile of |tr(eps)| over both, so a corner singularity
// does not wash the map out; the bar says so), the difference on its own.
void render_strain_comparison(const std::filesystem::path& png, const std::string& title,
                              const FieldBlock& block);

struct Series {
  std::string name;
  std::vector<double> x, y;
};
// A log-log line chart with markers, the legend at the bottom right (errors against spacing
// rise to the right and leave that corner empty).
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
