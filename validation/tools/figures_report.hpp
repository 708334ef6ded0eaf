#pragma once
// msdm-validate figures: the thesis figures the project can reproduce (validation/figures.toml),
// each as a PNG, the CSV behind it and a line in figures.md that says which thesis figure it
// reproduces, what the thesis showed, what we got and whether the claim holds (the wear
// suite's checks on the figure's own runs). Optionally a gallery page (docs/gallery.md).

#include "msdm_reports/json_schema.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::validation {

struct FigureSweep {
  std::string name, case_file;
  std::vector<long> seeds; // re-runs with these seeds: error bars (empty: the case's own seeds)
};

struct FigureSpec {
  std::string id;   // thesis figure number, e.g. "3-5"
  std::string kind; // curves | strain_maps | microstructure | pass_movie
  std::string sweep, case_file;
  std::string x, y, series;
  std::vector<std::string> values; // the series shown, in order
  std::vector<std::string> labels; // their legend entries ("20 % SiC"); default from the values
  std::string title, x_label, y_label, thesis;
  std::vector<std::string> claims; // ids of the claims file's claims checked on this figure
  // curves: ids of other curve figures drawn beside this one in its PNG (other models of the
  // same claim, each in its own units), their verdicts listed with this figure's
  std::vector<std::string> beside;
  bool log_x = false;
  int frames = 4; // pass_movie: frames in the PNG strip
};

struct FigureSuiteSpec {
  std::string file, claims_file;
  std::vector<FigureSweep> sweeps;
  std::vector<FigureSpec> figures;
};

FigureSuiteSpec read_figure_suite(const std::string& path); // throws msdm::InputError

struct FigureOptions {
  std::filesystem::path out;
  std::filesystem::path gallery; // folder for gallery.md and its images (empty: none)
  std::vector<std::string> only; // figure ids (empty: all)
  int jobs = 1;
  bool resume = false;
  bool quiet = false;
};

// The CSV behind each kind of figure, declared once (`msdm-validate schema figure_KIND.csv`,
// KIND one of curves, strain_maps, microstructure, pass_movie). A curves figure's first four
// column names are its own keys: {series} (e.g. material), {x} (the swept key) and {y}
// (the measure) stand for them.
const std::vector<std::string>& figure_csv_names();
std::string figure_csv_markdown(const std::string& name);
// figures.json, declared once (`msdm-validate schema figures.json [--check FILE]`).
const std::vector<reports::JsonKey>& figures_json_keys();

// Runs what the chosen figures need and writes them; returns the exit code (0; 1 when a
// figure could not be drawn, e.g. no X display, or came out blank).
int run_figures(const FigureSuiteSpec& spec, const FigureOptions& opt);

} // namespace msdm::validation
