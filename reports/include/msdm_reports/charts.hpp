#pragma once
// Figures for the thesis-figure gallery (msdm-validate figures): line charts with error bars,
// a strip of simulation frames, and a check that a PNG is not blank. Rendering needs an X
// display (can_render() in field_report.hpp; xvfb-run provides one).

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::reports {

struct ChartSeries {
  std::string name;
  std::vector<double> x, y;
  std::vector<double> sd; // error bar half-heights (empty or 0: none)
};

// Where a chart's legend goes: top right, or bottom right for data that rise to the right (a
// convergence plot's errors against the spacing), which leave that corner empty.
enum class LegendAt { top_right, bottom_right };

// A line chart with markers, a legend, axis titles (with units, or "relative"), and vertical
// error bars of +-sd where given; linear axes (y from 0 for data >= 0) or logarithmic ones.
void render_line_chart(const std::filesystem::path& png, const std::string& title,
                       const std::string& x_label, const std::string& y_label,
                       const std::vector<ChartSeries>& series, bool log_x = false,
                       bool log_y = false, LegendAt legend = LegendAt::top_right);

// Several such charts side by side in one PNG under one title, each with its own axes (the
// panels may show different models in different units).
struct ChartPanel {
  std::string title, x_label, y_label;
  std::vector<ChartSeries> series;
  bool log_x = false, log_y = false;
};
void render_chart_panels(const std::filesystem::path& png, const std::string& title,
                         const std::vector<ChartPanel>& panels);

// Frames (.vtu written by write_frame_vtu) side by side, sites and bonds coloured by body, one
// caption per frame, the same view for all.
void render_frame_strip(const std::filesystem::path& png, const std::string& title,
                        const std::vector<std::filesystem::path>& frames,
                        const std::vector<std::string>& captions);

// A grid of verdicts (rows x columns), one coloured cell each: 0 does not hold (red), 1 holds
// (green), 2 unresolved (amber), 3 untestable (grey); each cell with a short text (a number), a
// legend of the colours below. Row labels on the left, column labels above.
void render_verdict_grid(const std::filesystem::path& png, const std::string& title,
                         const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                         const std::vector<std::vector<int>>& verdict,
                         const std::vector<std::vector<std::string>>& text);

// Share of the PNG's pixels that differ from its most common colour (the background): 0 for a
// blank image. Throws std::runtime_error when the file cannot be read as a PNG.
double png_ink_fraction(const std::filesystem::path& png);

} // namespace msdm::reports
