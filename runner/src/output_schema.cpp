#include "msdm_runner/output_schema.hpp"

#include "msdm/input_error.hpp"
#include "msdm_reports/vtu_check.hpp"
#include "msdm_reports/vtu_schema.hpp"
#include "msdm_runner/summary_schema.hpp"
#include "msdm_runner/sweep_table.hpp"
#include "run_tables.hpp"
#include "sites_table.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace msdm::runner {

const std::vector<std::string>& schema_files() {
  static const std::vector<std::string> files = {"sweep.csv",
                                                 "passes.csv",
                                                 "history.csv",
                                                 "worn_sites.csv",
                                                 "summary.json",
                                                 "lattice.vtu",
                                                 "frame.vtu",
                                                 "sites.csv",
                                                 "pressed_sand/summary.json",
                                                 "thesis_code/summary.json"};
  return files;
}

std::string schema_markdown(std::string_view file) {
  if (file == "sweep.csv")
    return sweep_columns_markdown();
  if (file == "passes.csv")
    return reports::csv_markdown(passes_columns());
  if (file == "history.csv")
    return reports::csv_markdown(history_columns());
  if (file == "worn_sites.csv")
    return reports::csv_markdown(worn_site_columns());
  if (file == "thesis_code/summary.json")
    return summary_markdown(thesis_code_summary_keys());
  if (file == "pressed_sand/summary.json")
    return summary_markdown(pressed_sand_summary_keys());
  if (file == "sites.csv")
    return reports::csv_markdown(sites_columns());
  if (file == "summary.json")
    return g65_summary_markdown();
  if (file == "lattice.vtu")
    return reports::vtu_markdown(reports::lattice_vtu_arrays());
  if (file == "frame.vtu")
    return reports::vtu_markdown(reports::frame_vtu_arrays());
  throw std::invalid_argument("no declared columns for " + std::string(file));
}

int check_written_file(std::string_view file, const std::filesystem::path& written) {
  if (file == "lattice.vtu" || file == "frame.vtu") {
    const auto& arrays =
        file == "lattice.vtu" ? reports::lattice_vtu_arrays() : reports::frame_vtu_arrays();
    return reports::report_vtk_check(written, reports::check_vtu_arrays(written, arrays),
                                     arrays.size());
  }
  const std::vector<JsonKey>* keys =
      file == "summary.json"                ? &g65_summary_keys()
      : file == "pressed_sand/summary.json" ? &pressed_sand_summary_keys()
      : file == "thesis_code/summary.json"  ? &thesis_code_summary_keys()
                                            : nullptr;
  if (!keys)
    throw InputError({"(command line)", 0}, "--check", written.string(),
                     "only for a summary.json (summary.json, pressed_sand/summary.json, "
                     "thesis_code/summary.json) or a VTK file (lattice.vtu, frame.vtu)");
  const nlohmann::json js = reports::read_json_file(written);
  // A rubber-wheel run's keys depend on its preset, which the file records.
  const bool thesis =
      file == "summary.json" && js.is_object() && js.value("preset", "") == "thesis";
  return reports::report_json_check(written, js, *keys, thesis);
}

} // namespace msdm::runner
