#include "report_schemas.hpp"

#include "figures_report.hpp"
#include "msdm/input_error.hpp"
#include "msdm_reports/vtu_check.hpp"
#include "msdm_validation/ladder.hpp"
#include "msdm_validation/strain_blocks.hpp"
#include "strain_report.hpp"
#include "wear_report.hpp"

#include <fmt/format.h>
#include <map>

namespace msdm::validation {

namespace fs = std::filesystem;

namespace {

const std::map<std::string, const std::vector<reports::JsonKey>*>& json_files() {
  static const std::map<std::string, const std::vector<reports::JsonKey>*> files = {
      {"wear/summary.json", &wear_summary_keys()},
      {"ladder.json", &ladder_json_keys()},
      {"strain/summary.json", &strain_summary_keys()},
      {"figures.json", &figures_json_keys()}};
  return files;
}

std::string csv_markdown(const std::string& file) {
  if (file == "claims.csv")
    return reports::csv_markdown(claims_columns());
  if (file == "ladder.csv")
    return reports::csv_markdown(ladder_csv_columns());
  return figure_csv_markdown(file);
}

// report.vtm: the root's arrays, then a block's.
std::string vtm_markdown() {
  return "Root (field data):\n\n" + reports::vtu_markdown(report_vtm_root_arrays()) +
         "\nEach block (one per comparison and convergence level):\n\n" +
         reports::vtu_markdown(strain_block_arrays());
}

} // namespace

const std::vector<std::string>& report_schema_files() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"claims.csv",  "wear/summary.json",   "ladder.csv",
                                  "ladder.json", "strain/summary.json", "figures.json",
                                  "report.vtm"};
    for (const std::string& f : figure_csv_names())
      n.push_back(f);
    return n;
  }();
  return names;
}

int run_report_schema(const std::string& file, const fs::path& check) {
  if (file == "report.vtm") {
    if (check.empty()) {
      fmt::print("{}", vtm_markdown());
      return 0;
    }
    return reports::report_vtk_check(
        check, reports::check_vtm_arrays(check, report_vtm_root_arrays(), strain_block_arrays()),
        report_vtm_root_arrays().size() + strain_block_arrays().size());
  }
  const auto json = json_files().find(file);
  if (json == json_files().end()) {
    if (!check.empty())
      throw InputError({"(command line)", 0}, "--check", check.string(),
                       "only for a JSON file (wear/summary.json, ladder.json, "
                       "strain/summary.json, figures.json) or report.vtm");
    fmt::print("{}", csv_markdown(file));
    return 0;
  }
  if (check.empty()) {
    fmt::print("{}", reports::summary_markdown(*json->second));
    return 0;
  }
  return reports::check_json_file(check, *json->second);
}

} // namespace msdm::validation
