#pragma once
// What msdm-fem writes, declared once (issue 16): the columns of sites.csv, contact.csv and
// snapshots.csv and the keys of its three kinds of summary.json. The writer makes its headers
// and lines from these lists, `msdm-fem schema FILE` prints them for docs/outputs.md (tested
// against the doc) and `--check` holds a written summary.json against its declaration (tested
// on written folders). No deal.II here: rows are plain structs the solve fills in.

#include "msdm_reports/csv_table.hpp"
#include "msdm_reports/json_schema.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace msdm::fem {

// One MSDM block site: FEM displacement and projected tr_eps at it, and averages over the cell
// holding it.
struct SiteRow {
  int i = 0, j = 0;
  double X_m = 0, Y_m = 0, ux_m = 0, uy_m = 0, tr_eps = 0;
  double sxx_Pa = 0, syy_Pa = 0, sxy_Pa = 0, eps_xx = 0, eps_yy = 0, eps_xy = 0;
  double tr_eps_cell = 0, alpha = 0;
};
// One contact candidate node.
struct ContactRow {
  double x_m = 0, force_N = 0, pressure_Pa = 0, gap_m = 0;
  bool active = false;
};
// One rubber-wheel snapshot.
struct SnapshotRow {
  double x_over_a = 0, x_m = 0, force_N = 0, contact_force_N = 0, min_tr_eps = 0, max_tr_eps = 0,
         max_alpha = 0;
  unsigned newton_iterations = 0;
  std::size_t dofs = 0;
  bool converged = false;
};

const std::vector<reports::CsvColumn<SiteRow>>& sites_columns();
const std::vector<reports::CsvColumn<ContactRow>>& contact_columns();
const std::vector<reports::CsvColumn<SnapshotRow>>& snapshots_columns();

// A solve's summary.json: a pressed-sand run (with the case echoed as "inputs") or one
// snapshot's sub-folder (with "snapshot": where the grain sits under the wheel).
const std::vector<reports::JsonKey>& solve_summary_keys();
const std::vector<reports::JsonKey>& snapshot_summary_keys();
// A rubber-wheel case's top folder: the snapshots listed.
const std::vector<reports::JsonKey>& snapshots_summary_keys();

// The names `msdm-fem schema` takes, and their Markdown tables; json_keys_of() is null for a CSV.
const std::vector<std::string>& schema_files();
std::string schema_markdown(std::string_view file);
const std::vector<reports::JsonKey>* json_keys_of(std::string_view file);

} // namespace msdm::fem
