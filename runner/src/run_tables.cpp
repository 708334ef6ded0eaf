#include "run_tables.hpp"

#include <cmath>

namespace msdm::runner {

namespace {
template <class T> std::string text(T v) {
  return fmt::format("{}", v);
}
std::string g6(double v) {
  return fmt::format("{:.6g}", v);
}
std::string g9(double v) {
  return fmt::format("{:.9g}", v);
}
// An empty cell for "none" (NaN), as a spreadsheet reads a missing value.
std::string g6_or_empty(double v) {
  return std::isnan(v) ? std::string() : g6(v);
}
} // namespace

const std::vector<reports::CsvColumn<PassRow>>& passes_columns() {
  static const std::vector<reports::CsvColumn<PassRow>> cols = {
      {"pass", "", "grain pass, from 1", [](const PassRow& r) { return text(r.pass); }},
      {"steps", "", "time steps of the pass", [](const PassRow& r) { return text(r.p->steps); }},
      {"worn_sites", "", "specimen sites worn in the pass (cluster count)",
       [](const PassRow& r) { return text(r.p->worn_sites); }},
      {"worn_isolated_sites", "", "of those, the ones the thesis code would count",
       [](const PassRow& r) { return text(r.p->worn_isolated_sites); }},
      {"above_surface_sites", "", "sites removed for rising above the surface (thesis option)",
       [](const PassRow& r) { return text(r.p->above_surface_sites); }},
      {"sand_lost_sites", "", "sites the grain lost",
       [](const PassRow& r) { return text(r.p->sand_lost_sites); }},
      {"sand_damage_pct", "%", "100 x sand lost / grain sites",
       [](const PassRow& r) { return g6(r.p->sand_damage_pct); }},
      {"ke_ie_ratio", "", "specimen kinetic over bond energy, summed over the pass's wear checks",
       [](const PassRow& r) { return g6(r.p->ke_ie_ratio()); }},
      {"broken_bonds", "", "bonds that failed in the pass",
       [](const PassRow& r) { return text(r.p->broken_bonds); }},
      {"max_contacts", "", "most grain-specimen contacts at one step",
       [](const PassRow& r) { return text(r.p->max_contacts); }},
      {"sand_first_break_spacings", "spacings",
       "wheel travel at the grain's first bond break (empty: none broke)",
       [](const PassRow& r) { return g6_or_empty(r.p->sand_first_break_spacings); }},
      {"grain_max_lean_spacings", "spacings",
       "largest lead of the grain's top row over its bottom row while both were whole",
       [](const PassRow& r) { return g6(r.p->grain_max_lean_spacings); }},
      {"grain_travel_spacings", "spacings",
       "how far the grain's centre moved along the path from its start (empty: nothing of it "
       "left)",
       [](const PassRow& r) { return g6_or_empty(r.p->grain_travel_spacings); }},
      {"unloaded_pct", "%", "share of the pass's steps at which the depth limit took the load off",
       [](const PassRow& r) { return g6(r.p->unloaded_pct()); }},
      {"start_lift_spacings", "spacings",
       "how far the grain was raised at its start so as not to start inside the specimen",
       [](const PassRow& r) { return g6(r.p->start_lift_spacings); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<HistoryRow>>& history_columns() {
  static const std::vector<reports::CsvColumn<HistoryRow>> cols = {
      {"pass", "", "grain pass, from 1", [](const HistoryRow& h) { return text(h.pass); }},
      {"step_in_pass", "", "steps into this pass",
       [](const HistoryRow& h) { return text(h.step_in_pass); }},
      {"step", "", "steps since the run began", [](const HistoryRow& h) { return text(h.step); }},
      {"time_s", "s", "step x dt (mass-scaled time)",
       [](const HistoryRow& h) { return g9(h.time_s); }},
      {"kinetic_J", "J", "specimen kinetic energy",
       [](const HistoryRow& h) { return g9(h.kinetic_J); }},
      {"internal_J", "J", "specimen bond energy",
       [](const HistoryRow& h) { return g9(h.internal_J); }},
      {"ke_ie", "", "kinetic over bond energy (0 while the bond energy is 0)",
       [](const HistoryRow& h) {
         return g6(h.internal_J > 0.0 ? h.kinetic_J / h.internal_J : 0.0);
       }},
      {"worn_sites", "", "specimen sites worn so far, all passes",
       [](const HistoryRow& h) { return text(h.worn_sites); }},
      {"sand_lost_sites", "", "sites this pass's grain has lost so far",
       [](const HistoryRow& h) { return text(h.sand_lost_sites); }},
      {"broken_bonds", "", "bonds broken in this pass so far",
       [](const HistoryRow& h) { return text(h.broken_bonds); }},
  };
  return cols;
}

const std::vector<reports::CsvColumn<WornSite>>& worn_site_columns() {
  static const std::vector<reports::CsvColumn<WornSite>> cols = {
      {"pass", "", "grain pass, from 1", [](const WornSite& w) { return text(w.pass); }},
      {"step", "", "steps since the run began (the wear check that took the site out)",
       [](const WornSite& w) { return text(w.step); }},
      {"column", "", "from the specimen's entry edge, 0 to nx - 1 (outside: an absorbing layer)",
       [](const WornSite& w) { return text(w.column); }},
      {"row_below_top", "", "rows below the specimen's top row (0: the top row)",
       [](const WornSite& w) { return text(w.row_below_top); }},
  };
  return cols;
}

std::string passes_csv(const std::vector<PassResult>& passes) {
  std::string s = reports::csv_header(passes_columns());
  for (std::size_t k = 0; k < passes.size(); ++k)
    s += reports::csv_line(passes_columns(), PassRow{int(k + 1), &passes[k]});
  return s;
}

} // namespace msdm::runner
