#include "fem_outputs.hpp"

#include "msdm_fem/fem_vtu_arrays.hpp"
#include "msdm_reports/summary_header.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace msdm::fem {

namespace {
using namespace reports::json_types;
using reports::JsonKey;
using reports::KeyScope;

std::string g17(double v) {
  return fmt::format("{:.17g}", v);
}
} // namespace

const std::vector<reports::CsvColumn<SiteRow>>& sites_columns() {
  using R = SiteRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"i", "", "the site's column in the MSDM block",
       [](const R& r) { return fmt::format("{}", r.i); }},
      {"j", "", "its row", [](const R& r) { return fmt::format("{}", r.j); }},
      {"X_m", "m", "its reference x", [](const R& r) { return g17(r.X_m); }},
      {"Y_m", "m", "its reference y", [](const R& r) { return g17(r.Y_m); }},
      {"ux_m", "m", "FEM displacement x at the site", [](const R& r) { return g17(r.ux_m); }},
      {"uy_m", "m", "FEM displacement y", [](const R& r) { return g17(r.uy_m); }},
      {"tr_eps", "",
       "in-plane trace of the strain at the site, the L2 projection onto the FE space",
       [](const R& r) { return g17(r.tr_eps); }},
      {"sxx_Pa", "Pa", "stress xx, average over the cell holding the site",
       [](const R& r) { return g17(r.sxx_Pa); }},
      {"syy_Pa", "Pa", "stress yy, cell average", [](const R& r) { return g17(r.syy_Pa); }},
      {"sxy_Pa", "Pa", "stress xy, cell average", [](const R& r) { return g17(r.sxy_Pa); }},
      {"eps_xx", "", "small strain xx, cell average", [](const R& r) { return g17(r.eps_xx); }},
      {"eps_yy", "", "small strain yy, cell average", [](const R& r) { return g17(r.eps_yy); }},
      {"eps_xy", "", "small strain xy (tensor component), cell average",
       [](const R& r) { return g17(r.eps_xy); }},
      {"tr_eps_cell", "", "in-plane trace of the strain, cell average",
       [](const R& r) { return g17(r.tr_eps_cell); }},
      {"alpha", "", "equivalent plastic strain, cell average",
       [](const R& r) { return g17(r.alpha); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<ContactRow>>& contact_columns() {
  using R = ContactRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"x_m", "m", "the contact candidate node's x", [](const R& r) { return g17(r.x_m); }},
      {"force_N", "N", "its contact force, compressive positive, times the thickness",
       [](const R& r) { return g17(r.force_N); }},
      {"pressure_Pa", "Pa",
       "lumped pressure: the force over the node's share of the contact line and the thickness",
       [](const R& r) { return g17(r.pressure_Pa); }},
      {"gap_m", "m", "the gap at the node after the solve",
       [](const R& r) { return g17(r.gap_m); }},
      {"active", "", "1 when the node is in contact",
       [](const R& r) { return std::string(r.active ? "1" : "0"); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<SnapshotRow>>& snapshots_columns() {
  using R = SnapshotRow;
  static const std::vector<reports::CsvColumn<R>> cols = {
      {"x_over_a", "", "the grain's position in the wheel contact over its half-width a",
       [](const R& r) { return fmt::format("{}", r.x_over_a); }},
      {"x_m", "m", "that position", [](const R& r) { return g17(r.x_m); }},
      {"force_N", "N", "the grain's share of the wheel load there (the load applied)",
       [](const R& r) { return g17(r.force_N); }},
      {"contact_force_N", "N", "the contact force the solve carried",
       [](const R& r) { return g17(r.contact_force_N); }},
      {"min_tr_eps", "", "smallest projected tr_eps at the block's sites",
       [](const R& r) { return g17(r.min_tr_eps); }},
      {"max_tr_eps", "", "largest projected tr_eps at the block's sites",
       [](const R& r) { return g17(r.max_tr_eps); }},
      {"max_equivalent_plastic_strain", "", "largest equivalent plastic strain",
       [](const R& r) { return g17(r.max_alpha); }},
      {"newton_iterations", "", "Newton iterations of the solve",
       [](const R& r) { return fmt::format("{}", r.newton_iterations); }},
      {"dofs", "", "degrees of freedom", [](const R& r) { return fmt::format("{}", r.dofs); }},
      {"converged", "", "1 when the solve converged",
       [](const R& r) { return std::string(r.converged ? "1" : "0"); }},
  };
  return cols;
}

namespace {
// The keys every solve's summary.json has; 'extra' (inputs or snapshot) in between.
std::vector<JsonKey> solve_keys(const std::vector<JsonKey>& extra) {
  std::vector<JsonKey> k = reports::with_summary_header({
      {"case_file", kString, "", "the case file solved"},
      {"fem", kObject, "", "the FEM options used (case [fem] with the command line's overrides)"},
      {"fem.loading", kString, "", "grain, punch or patch"},
      {"fem.degree", kInteger, "", "element degree (1: Q1, 2: Q2)"},
      {"fem.refine", kInteger, "", "elements per lattice spacing"},
      {"fem.constants", kString, "", "material or lattice elastic constants"},
      {"fem.adaptive_cycles", kInteger, "", "Kelly refinement cycles after the first solve"},
      {"fem.adaptive_fraction", kNumber, "", "fraction of cells refined per cycle"},
      {"fem.plane", kString, "", "plane stress or plane strain"},
      {"solver", kObject, "", "how the solve went"},
      {"solver.converged", kBoolean, "", "whether Newton and the active set converged"},
      {"solver.newton_iterations", kInteger, "", "Newton iterations, all cycles"},
      {"solver.active_set_iterations", kInteger, "", "active-set iterations"},
      {"solver.linear_solves", kInteger, "", "linear systems solved"},
      {"solver.linear_iterations", kInteger, "", "CG iterations (0 for the direct solver)"},
      {"solver.linear_solver", kString, "", "the linear solver, in words"},
      {"solver.relative_residual", kNumber, "", "the last Newton residual over the first"},
      {"solver.dofs", kInteger, "", "degrees of freedom of the last mesh"},
      {"solver.cells", kInteger, "", "cells of the last mesh"},
      {"solver.mpi_ranks", kInteger, "", "MPI ranks that took part"},
      {"solver.cycles", kObjects, "", "one entry per mesh (1 + adaptive cycles)"},
      {"solver.cycles[].dofs", kInteger, "", "its degrees of freedom"},
      {"solver.cycles[].cells", kInteger, "", "its cells"},
      {"solver.cycles[].newton_iterations", kInteger, "", "its Newton iterations"},
      {"solver.cycles[].linear_iterations", kInteger, "", "its CG iterations"},
      {"solver.cycles[].contact_force_N", kNumber, "N", "its contact force"},
      {"solver.cycles[].seconds", kNumber, "s", "its wall time"},
  });
  k.insert(k.end(), extra.begin(), extra.end());
  const std::vector<JsonKey> rest = {
      {"results", kObject, "", "what the solve found"},
      {"results.force_N", kNumber, "N", "the load applied to the grain"},
      {"results.contact_force_N", kNumber, "N", "the contact force carried (equals the load)"},
      {"results.reaction_N", kNumber, "N", "the support's reaction (equals the load)"},
      {"results.active_contacts", kInteger, "", "contact nodes in contact"},
      {"results.candidate_contacts", kInteger, "", "contact candidate nodes"},
      {"results.max_equivalent_plastic_strain", kNumber, "", "largest equivalent plastic strain"},
      {"results.min_tr_eps_at_sites", kNumber, "", "smallest projected tr_eps at the sites"},
      {"results.max_tr_eps_at_sites", kNumber, "", "largest projected tr_eps at the sites"},
      {"timings_s", kObject, "s", "wall time by phase"},
      {"timings_s.total", kNumber, "s", "the whole solve"},
      {"timings_s.setup", kNumber, "s", "mesh and dofs"},
      {"timings_s.assembly", kNumber, "s", "assembly"},
      {"timings_s.linear_solve", kNumber, "s", "linear solves"},
      {"timings_s.projection", kNumber, "s", "projecting tr_eps onto the FE space"},
      {"files", kStrings, "", "the files the solve wrote into its folder"},
  };
  k.insert(k.end(), rest.begin(), rest.end());
  return k;
}
} // namespace

const std::vector<JsonKey>& solve_summary_keys() {
  static const std::vector<JsonKey> keys =
      solve_keys({{"inputs", kObject, "", "the case file echoed, as parsed", KeyScope::open}});
  return keys;
}

const std::vector<JsonKey>& snapshot_summary_keys() {
  static const std::vector<JsonKey> keys = solve_keys({
      {"snapshot", kObject, "", "where the grain sits under the wheel"},
      {"snapshot.g65_case", kString, "", "the rubber-wheel case"},
      {"snapshot.x_over_a", kNumber, "", "the position over the contact half-width a"},
      {"snapshot.x_m", kNumber, "m", "the position"},
      {"snapshot.contact_half_width_m", kNumber, "m", "a, Hertz's half-width of the wheel contact"},
      {"snapshot.wheel_pressure_Pa", kNumber, "Pa", "the wheel's Hertz pressure at the position"},
  });
  return keys;
}

const std::vector<JsonKey>& snapshots_summary_keys() {
  static const std::vector<JsonKey> keys = reports::with_summary_header({
      {"case_file", kString, "", "the rubber-wheel case"},
      {"inputs", kObject, "", "the case file echoed, as parsed", KeyScope::open},
      {"contact_half_width_m", kNumber, "m", "a, Hertz's half-width of the wheel contact"},
      {"peak_pressure_Pa", kNumber, "Pa", "Hertz's peak pressure"},
      {"snapshots", kObjects, "", "one entry per position, in --positions order"},
      {"snapshots[].folder", kString, "", "its sub-folder (a solve's files)"},
      {"snapshots[].x_over_a", kNumber, "", "the position over a"},
      {"snapshots[].x_m", kNumber, "m", "the position"},
      {"snapshots[].force_N", kNumber, "N", "the grain's share of the wheel load there"},
      {"snapshots[].contact_force_N", kNumber, "N", "the contact force the solve carried"},
      {"snapshots[].min_tr_eps_at_sites", kNumber, "", "smallest projected tr_eps at the sites"},
      {"snapshots[].max_tr_eps_at_sites", kNumber, "", "largest projected tr_eps at the sites"},
      {"snapshots[].converged", kBoolean, "", "whether the solve converged"},
  });
  return keys;
}

const std::vector<std::string>& schema_files() {
  static const std::vector<std::string> files = {
      "summary.json", "snapshot/summary.json", "snapshots/summary.json",
      "sites.csv",    "contact.csv",           "snapshots.csv",
      "fem.vtu"};
  return files;
}

const std::vector<JsonKey>* json_keys_of(std::string_view file) {
  if (file == "summary.json")
    return &solve_summary_keys();
  if (file == "snapshot/summary.json")
    return &snapshot_summary_keys();
  if (file == "snapshots/summary.json")
    return &snapshots_summary_keys();
  return nullptr;
}

std::string schema_markdown(std::string_view file) {
  if (const auto* keys = json_keys_of(file))
    return reports::summary_markdown(*keys);
  if (file == "sites.csv")
    return reports::csv_markdown(sites_columns());
  if (file == "contact.csv")
    return reports::csv_markdown(contact_columns());
  if (file == "snapshots.csv")
    return reports::csv_markdown(snapshots_columns());
  if (file == "fem.vtu")
    return reports::vtu_markdown(fem_vtu_arrays());
  throw std::logic_error(fmt::format("msdm-fem schema: no declaration for {}", file));
}

} // namespace msdm::fem
