#include "msdm_runner/summary_schema.hpp"

#include "msdm_reports/summary_header.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <tuple>

namespace msdm::runner {

namespace {

using json = nlohmann::json;

using namespace json_types;

// material_summary_json()'s keys (run_record.cpp) under 'prefix'.
void add_material(std::vector<JsonKey>& keys, const std::string& prefix) {
  auto key = [&](const char* name, std::string_view type, std::string_view unit,
                 std::string_view meaning) {
    keys.push_back({prefix + "." + name, type, unit, meaning, KeyScope::every});
  };
  key("name", kString, "", "the materials table's name");
  key("E_Pa", kNumber, "Pa", "Young's modulus");
  key("sigma_y_Pa", kNumber, "Pa", "yield stress");
  key("sigma_T_Pa", kNumber, "Pa", "tensile strength");
  key("eps_y", kNumber, "", "yield strain, sigma_y / E");
  key("eps_T", kNumber, "", "strain at the tensile strength");
  key("eps_f", kNumber, "", "fracture strain");
  key("Ep_Pa", kNumber, "Pa", "plastic (hardening) modulus, from sigma_y, sigma_T, eps_T");
  key("rho_kg_m3", kNumber, "kg/m^3", "density");
  key("poisson", kNumber, "", "Poisson ratio");
  key("brittle", kBoolean, "", "breaks without yielding");
  key("hardness_HRC", kNumber, "HRC", "hardness (reported, never a model input; 0: not given)");
  key("source", kString, "", "where the values come from");
}

std::vector<JsonKey> declare() {
  using S = KeyScope;
  std::vector<JsonKey> k = reports::with_summary_header({
      {"problem", kString, "", "`g65`"},
      {"preset", kString, "", "`physical` or `thesis`"},
      {"case_file", kString, "", "the case file as given"},
      {"materials_file", kString, "", "the materials table the case read"},
      {"run", kString, "", "the run's name (in a sweep: its folder under runs/)"},
      {"swept", kObject, "", "the swept keys' values of this run (empty outside a sweep)", S::open},
      {"inputs", kObject, "", "the case file as read, as JSON", S::open},
      {"calibration", kObject, "", "the one global calibration set (docs/g65.md)"},
      {"calibration.preset", kString, "", "the preset the set belongs to"},
      {"calibration.load_sharing", kNumber, "",
       "divides the wheel's Hertz load among the grains in the contact", S::physical},
      {"calibration.mass_scale", kNumber, "", "site mass multiplier (quasi-static limit)",
       S::physical},
      {"calibration.wheel_radius_m", kNumber, "m", "rubber wheel radius", S::physical},
      {"calibration.wheel_width_m", kNumber, "m", "rubber wheel width", S::physical},
      {"calibration.rubber_E_Pa", kNumber, "Pa", "rubber modulus for the Hertz contact",
       S::physical},
      {"calibration.dt_safety", kNumber, "", "time step as a fraction of the stable limit",
       S::physical},
      {"calibration.entry_ramp_spacings", kNumber, "spacings",
       "wheel travel over which a new grain's load rises (0: switched on at once)", S::physical},
      {"calibration.entry_spread_spacings", kNumber, "spacings",
       "grains start at a seeded uniform offset in [0, this) past the first free column (0: all "
       "at the same place)",
       S::physical},
      {"calibration.drive", kString, "",
       "the wheel's drag on the grain: `velocity_reset`, `kinematic`, `friction`, `friction_row` "
       "(its top row) or `guided` (the whole grain)",
       S::physical},
      {"calibration.drag_friction", kNumberOrNull, "",
       "rubber-on-grain friction coefficient of the friction drive (null for the others)",
       S::physical},
      {"calibration.depth_limit", kString, "", "the load reference: `surface` or `worn_surface`",
       S::physical},
      {"calibration.boundary", kString, "", "specimen sides and bottom: `fixed` or `absorbing`",
       S::physical},
      {"calibration.sides", kString, "",
       "specimen left and right sides: `fixed` or `periodic` (bonded to each other)", S::physical},
      {"calibration.units", kString, "", "the thesis's normalised units", S::thesis},
      {"calibration.grain_load", kString, "", "the thesis's grain load formula", S::thesis},
      {"calibration.speed_l0_per_time", kNumber, "l0 per time unit", "grain speed", S::thesis},
      {"calibration.dt", kNumber, "time unit", "the thesis's time step", S::thesis},
      {"calibration.sand", kObject, "", "the sand grain material"},
  });
  add_material(k, "calibration.sand");
  const std::vector<JsonKey> rest = {
      {"threads", kInteger, "", "OpenMP threads the run used"},
      {"specimen", kObject, "", "the specimen material"},
  };
  k.insert(k.end(), rest.begin(), rest.end());
  add_material(k, "specimen");
  const std::vector<JsonKey> more = {
      {"lattice", kObject, "", "the resolved lattice"},
      {"lattice.stencil", kString, "", "`moore` or `von_neumann`"},
      {"lattice.plane", kString, "", "`strain` or `stress`"},
      {"lattice.surface", kString, "", "free-surface rule: `uniform` or `node_based`"},
      {"lattice.spacing_m", kNumber, "m", "site spacing l0"},
      {"lattice.thickness_m", kNumber, "m", "out-of-plane thickness t"},
      {"lattice.mass_scale", kNumber, "", "site mass multiplier"},
      {"lattice.specimen_sites", kIntegers, "", "[nx, ny] of the specimen"},
      {"lattice.grain_sites", kInteger, "", "grain edge in sites"},
      {"lattice.grains", kInteger, "", "grain passes of the run"},
      {"wheel", kObject, "", "the wheel and its contact"},
      {"wheel.load_N", kNumber, "N", "wheel load"},
      {"wheel.relative_load", kNumber, "", "load over the case's reference load"},
      {"wheel.speed_m_s", kNumber, "m/s", "wheel surface speed"},
      {"wheel.hertz_half_width_m", kNumber, "m", "Hertz contact half-width"},
      {"wheel.hertz_p_max_Pa", kNumber, "Pa", "Hertz peak pressure"},
      {"wheel.peak_grain_load_N", kNumber, "N", "load on a grain at the contact centre"},
      {"wheel.depth_limit", kString, "", "the load reference: `surface` or `worn_surface`"},
      {"time", kObject, "", "time stepping"},
      {"time.dt_s", kNumber, "s", "time step"},
      {"time.dt_critical_s", kNumber, "s", "stable limit 2 / omega_max"},
      {"time.dt_factor", kNumber, "", "the case's factor on the chosen step"},
      {"time.steps_per_pass_estimate", kInteger, "", "steps a pass was expected to take"},
      {"time.steps", kInteger, "", "steps of the whole run"},
      {"diagnostics", kObject, "", "how dynamic the run was"},
      {"diagnostics.ke_ie_ratio", kNumber, "", "specimen kinetic over bond energy, whole run"},
      {"diagnostics.wave_speed_m_s", kNumber, "m/s", "the lattice's wave speed"},
      {"diagnostics.speed_over_wave_speed", kNumber, "", "grain speed over the wave speed"},
      {"wear", kObject, "", "the wear of the whole run"},
      {"wear.count", kString, "", "how worn sites are counted: `clusters` or `isolated_sites`"},
      {"wear.worn_sites", kInteger, "", "specimen sites worn (by wear.count)"},
      {"wear.worn_isolated_sites", kInteger, "", "of those, the ones the thesis code would count"},
      {"wear.above_surface_sites", kInteger, "", "sites removed for rising above the surface"},
      {"wear.volume_loss_mm3", kNumber, "mm^3 (sites: thesis)", "worn volume"},
      {"wear.volume_unit", kString, "", "`mm^3`, or sites for the thesis preset"},
      {"wear.mean_sand_damage_pct", kNumber, "%", "mean share of a grain's sites it lost"},
      {"wear.failed_bonds", kObject, "", "bonds failed by the bond law, by kind"},
      {"wear.failed_bonds.matrix", kInteger, "", "inside the specimen's matrix phase"},
      {"wear.failed_bonds.particle", kInteger, "", "inside reinforcement particles"},
      {"wear.failed_bonds.interface", kInteger, "", "between matrix and particle"},
      {"microstructure", kObject, "", "the composite's particles (zeros for one phase)"},
      {"microstructure.reinforcement", kString, "", "particle material (empty for none)"},
      {"microstructure.fraction_asked", kNumber, "", "particle area fraction asked for"},
      {"microstructure.fraction_achieved", kNumber, "", "particle area fraction placed"},
      {"microstructure.particle_sites", kInteger, "", "particle edge in sites"},
      {"microstructure.interface_strength_Pa", kNumber, "Pa",
       "interface strength (-1: no interface criterion)"},
      {"microstructure.seed", kInteger, "", "the seed the particles were placed with"},
      {"passes", kObjects, "", "one entry per grain pass, as passes.csv"},
      {"passes[].steps", kInteger, "", "time steps of the pass"},
      {"passes[].worn_sites", kInteger, "", "sites worn in the pass"},
      {"passes[].worn_isolated_sites", kInteger, "", "of those, the thesis code's count"},
      {"passes[].above_surface_sites", kInteger, "", "sites removed for rising above the surface"},
      {"passes[].sand_damage_pct", kNumber, "%", "share of the grain's sites it lost"},
      {"passes[].ke_ie_ratio", kNumber, "", "kinetic over bond energy over the pass"},
      {"passes[].broken_bonds", kInteger, "", "bonds that failed in the pass"},
      {"passes[].sand_first_break_spacings", kNumberOrNull, "spacings",
       "wheel travel at the grain's first bond break (null: none broke)"},
      {"passes[].grain_max_lean_spacings", kNumber, "spacings",
       "largest lead of the grain's top row over its bottom row while both were whole"},
      {"passes[].grain_travel_spacings", kNumberOrNull, "spacings",
       "how far the grain's centre moved along the path from its start (null: nothing left)"},
      {"passes[].unloaded_pct", kNumberOrNull, "%",
       "share of the pass's steps at which the depth limit took the load off"},
      {"passes[].start_lift_spacings", kNumberOrNull, "spacings",
       "how far the grain was raised at its start so as not to start inside the specimen"},
      {"seed", kInteger, "", "the run's seed"},
      {"wear_rate", kObject, "", "steady-state wear rate over the passes (msdm/wear_rate.hpp)"},
      {"wear_rate.rate", kNumber, "mm^3/m (thesis: sites/length)",
       "volume worn per sliding distance"},
      {"wear_rate.ci95_half", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "half-width of its 95 % interval (null: too few batches)"},
      {"wear_rate.u_stat", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "its standard uncertainty: the batch rates' standard error (null: too few batches)"},
      {"wear_rate.unit", kString, "", "the rate's unit, in words"},
      {"wear_rate.passes", kInteger, "", "passes the estimate used"},
      {"wear_rate.run_in_passes", kInteger, "", "passes dropped as run-in (MSER)"},
      {"wear_rate.batches", kInteger, "", "batches of the batch-means interval"},
      {"wear_rate.stationary", kBoolean, "",
       "whether the passes after run-in look stationary (no drift, run-in settled)"},
      {"wear_rate.drift_per_batch", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "slope of the batch rates after the run-in (per batch; stationary when its interval holds "
       "0)"},
      {"wear_rate.drift_ci95_half", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "half-width of that slope's 95 % interval"},
      {"wear_rate.run_in_settled", kBoolean, "",
       "false when MSER over 3/4 of the run cuts past its half: the run is too short"},
      {"wear_rate.late_run_in_passes", kInteger, "", "that search's cut"},
      {"wear_rate.u_run_in", kNumber, "mm^3/m (thesis: sites/length)",
       "numerical uncertainty of an unsettled run-in: the rate's change at the late cut (else 0)"},
      {"wear_rate.method", kString, "", "the estimator, in words"},
      {"wear_rate.by_passes", kObjects, "",
       "the estimate on the first N passes (N = 6, 12, 18, ...; the whole run last)"},
      {"wear_rate.by_passes[].passes", kInteger, "", "N"},
      {"wear_rate.by_passes[].rate", kNumber, "mm^3/m (thesis: sites/length)",
       "the rate on N passes"},
      {"wear_rate.by_passes[].ci95_half", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "its 95 % half-width"},
      {"wear_rate.by_passes[].run_in_passes", kInteger, "", "its run-in"},
      {"wear_rate.by_passes[].stationary", kBoolean, "", "its stationarity flag"},
      {"timings_s", kObject, "s", "wall times"},
      {"timings_s.total", kNumber, "s",
       "the whole run: every invocation of a resumed or extended run summed"},
      {"timings_s.this_invocation", kNumber, "s", "the last invocation"},
      {"timings_s.per_pass", kNumber, "s",
       "this_invocation over the passes it ran (a pass resumed mid-way counts as one)"},
      {"files", kStrings, "", "the files the run wrote into its folder"},
  };
  k.insert(k.end(), more.begin(), more.end());
  return k;
}

} // namespace

const std::vector<JsonKey>& g65_summary_keys() {
  static const std::vector<JsonKey> keys = declare();
  return keys;
}

namespace {
// The rubber-wheel declaration's keys at these paths (space-separated; "specimen.*" takes every
// key under specimen), in its order: the other summaries share these keys and their meanings.
std::vector<JsonKey> g65_keys_at(std::string_view paths) {
  std::vector<std::string> wanted;
  std::size_t at = 0;
  while (at < paths.size()) {
    const std::size_t end = std::min(paths.find(' ', at), paths.size());
    if (end > at)
      wanted.emplace_back(paths.substr(at, end - at));
    at = end + 1;
  }
  std::vector<JsonKey> out;
  for (const JsonKey& k : g65_summary_keys())
    for (const std::string& w : wanted)
      if (k.path == w ||
          (w.size() > 2 && w.ends_with(".*") && k.path.rfind(w.substr(0, w.size() - 1), 0) == 0)) {
        out.push_back(k);
        break;
      }
  return out;
}
} // namespace

namespace {
// constants_json()'s keys under 'prefix'.
void add_constants(std::vector<JsonKey>& keys, const std::string& prefix,
                   std::string_view meaning) {
  keys.push_back({prefix, kObject, "", meaning, KeyScope::every});
  for (const auto& [name, unit, what] :
       std::vector<std::tuple<const char*, std::string_view, std::string_view>>{
           {"C11_Pa", "Pa", "stiffness C11"},
           {"C12_Pa", "Pa", "stiffness C12"},
           {"C44_Pa", "Pa", "shear stiffness C44"},
           {"E_Pa", "Pa", "in-plane Young's modulus"},
           {"nu", "", "in-plane Poisson ratio"},
           {"isotropy_ratio", "", "2 C44 / (C11 - C12); 1 for an isotropic lattice"}})
    keys.push_back({prefix + "." + name, kNumber, unit, what, KeyScope::every});
}

std::vector<JsonKey> declare_pressed_sand() {
  std::vector<JsonKey> k = g65_keys_at("tool version case_file materials_file inputs threads "
                                       "lattice lattice.stencil lattice.plane lattice.surface "
                                       "lattice.spacing_m lattice.thickness_m");
  k.insert(k.begin() + 2, {"problem", kString, "", "`pressed_sand`", KeyScope::every});
  const std::vector<JsonKey> own = {
      {"lattice.refine", kInteger, "", "refinement (spacing divided by it)"},
      {"lattice.block_sites", kIntegers, "", "[nx, ny] of the block"},
      {"lattice.grain_sites", kInteger, "", "grain edge in sites"},
      {"lattice.sites", kInteger, "", "sites in the lattice (block and grain)"},
      {"lattice.bytes_per_site", kNumber, "B", "memory per site"},
      {"lattice.bond_classes", kObjects, "", "one entry per bond class"},
      {"lattice.bond_classes[].unlike", kBoolean, "", "a bond between two phases"},
      {"lattice.bond_classes[].L_m", kNumber, "m", "rest length"},
      {"lattice.bond_classes[].k_e_N_m", kNumber, "N/m", "elastic stiffness"},
      {"lattice.bond_classes[].k_p_N_m", kNumber, "N/m", "loading tangent past yield"},
      {"lattice.bond_classes[].H_N_m", kNumber, "N/m",
       "isotropic hardening modulus per unit plastic stretch"},
      {"lattice.bond_classes[].f_y0_N", kNumberOrNull, "N", "initial yield force (null: none)"},
      {"lattice.bond_classes[].eps_f", kNumberOrNull, "",
       "failure strain (unlike bonds: the matrix half's; null: never)"},
      {"lattice.bond_classes[].eps_cf", kNumberOrNull, "",
       "unlike bonds: the particle half's failure strain (null: never)"},
      {"lattice.bond_classes[].k_c_N_m", kNumber, "N/m",
       "stiffness of the particle half (unlike bonds)"},
      {"lattice.bond_classes[].f_interface_N", kNumberOrNull, "N",
       "interface cohesive strength (null: none)"},
      {"materials", kObject, "", "the two materials"},
      {"materials.block", kObject, "", "the block's material"},
  };
  k.insert(k.end(), own.begin(), own.end());
  add_material(k, "materials.block");
  k.push_back({"materials.grain", kObject, "", "the grain's material", KeyScope::every});
  add_material(k, "materials.grain");
  k.push_back({"effective_constants_block", kObject, "",
               "the block's elastic constants (docs/decisions.md)", KeyScope::every});
  add_constants(k, "effective_constants_block.analytic", "from the bond constants, in closed form");
  add_constants(k, "effective_constants_block.measured",
                "measured on a lattice patch under small homogeneous strains");
  const std::vector<JsonKey> rest = {
      {"load", kObject, "", "the load on the grain"},
      {"load.force_N", kNumber, "N", "force pressing the grain down"},
      {"load.grain_guided", kBoolean, "", "the grain moves vertically only"},
      {"solver", kObject, "", "the static solve"},
      {"solver.method", kString, "", "the solver, in words"},
      {"solver.tolerance", kNumber, "", "target residual over the load"},
      {"solver.dt_s", kNumber, "s", "pseudo time step"},
      {"solver.dt_critical_s", kNumber, "s", "stable limit 2 / omega_max"},
      {"solver.iterations", kInteger, "", "relaxation iterations"},
      {"solver.residual_N", kNumber, "N", "final out-of-balance force"},
      {"solver.relative_residual", kNumber, "", "final residual over the load"},
      {"solver.converged", kBoolean, "", "whether the tolerance was reached"},
      {"solver.failure", kString, "", "why it stopped early (empty when it did not)"},
      {"solver.contacts", kInteger, "", "grain-block contacts at the end"},
      {"solver.broken_bonds", kInteger, "", "bonds that failed"},
      {"results", kObject, "", "the static state"},
      {"results.reaction_N", kNumber, "N", "support reaction (equals the load when converged)"},
      {"results.min_tr_eps", kNumber, "", "smallest tr(eps) in the block"},
      {"results.min_tr_eps_at_m", kNumbers, "m", "[X, Y] (reference position) where it is"},
      {"results.max_tr_eps", kNumber, "", "largest tr(eps) in the block"},
      {"results.yielded_bonds", kInteger, "", "bonds past their yield force"},
      {"timings_s", kObject, "", "wall times"},
      {"timings_s.build", kNumber, "s", "building the lattice"},
      {"timings_s.solve", kNumber, "s", "the relaxation"},
      {"timings_s.output", kNumber, "s", "writing sites.csv and lattice.vtu"},
      {"files", kStrings, "", "the files the run wrote into its folder"},
  };
  k.insert(k.end(), rest.begin(), rest.end());
  return k;
}
} // namespace

namespace {
// The replica writes a rubber-wheel summary's frame (the keys a reader of sweep.csv needs, taken
// from the g65 declaration by path) and its own block: the program's inputs and counts.
std::vector<JsonKey> declare_thesis_code() {
  std::vector<JsonKey> k = g65_keys_at(
      "tool version problem case_file materials_file run swept inputs threads specimen "
      "specimen.* lattice lattice.stencil lattice.specimen_sites lattice.grain_sites wheel "
      "wheel.relative_load time time.steps diagnostics wear wear.worn_sites "
      "wear.worn_isolated_sites wear.above_surface_sites wear.mean_sand_damage_pct "
      "wear.failed_bonds wear.failed_bonds.matrix wear.failed_bonds.particle "
      "wear.failed_bonds.interface microstructure microstructure.* seed timings_s "
      "timings_s.total files");
  const std::vector<JsonKey> own = {
      {"preset", kString, "", "`thesis_code`"},
      {"calibration", kObject, "", "the program's units"},
      {"calibration.preset", kString, "", "`thesis_code`"},
      {"calibration.units", kString, "", "the program's units, in words"},
      {"calibration.input_line", kString, "", "the program's input line"},
      {"calibration.note", kString, "", "what the replica is"},
      {"thesis_code", kObject, "", "the program's inputs, switches and counts (thesis_code.md)"},
      {"thesis_code.input_line", kString, "", "Eem Epm Km Kmf Ro as the program reads them"},
      {"thesis_code.Eem", kNumber, "100 GPa", "metal bond stiffness, elastic (E / 100 GPa)"},
      {"thesis_code.Epm", kNumber, "100 GPa", "metal bond stiffness past yield"},
      {"thesis_code.Km", kNumber, "bond lengths", "bond length at yield, 1 + sigma_y / E"},
      {"thesis_code.Kmf", kNumber, "bond lengths", "bond length at fracture, 1 + eps_f"},
      {"thesis_code.Ro", kNumber, "g/cm^3", "density"},
      {"thesis_code.relative_load", kNumber, "", "the wheel load over the reference load"},
      {"thesis_code.ad", kNumber, "columns", "contact half-width round(29 sqrt(Fnn))"},
      {"thesis_code.qq", kNumber, "column", "entry column round(O + ad)"},
      {"thesis_code.qq1", kNumber, "column", "exit column round(O - ad)"},
      {"thesis_code.peak_load", kNumber, "program units",
       "Fm, the grain load at the contact centre"},
      {"thesis_code.switches", kObject, "", "each slip switch's value (thesis_code.md section 12)"},
      {"thesis_code.switches.Q1", kString, "", "switch Q1"},
      {"thesis_code.switches.Q2", kString, "", "switch Q2"},
      {"thesis_code.switches.Q3", kString, "", "switch Q3"},
      {"thesis_code.switches.Q4", kString, "", "switch Q4"},
      {"thesis_code.switches.Q5", kString, "", "switch Q5"},
      {"thesis_code.switches.Q6", kString, "", "switch Q6"},
      {"thesis_code.switches.Q7", kString, "", "switch Q7"},
      {"thesis_code.switches.Q8", kString, "", "switch Q8"},
      {"thesis_code.switches.Q9", kString, "", "switch Q9"},
      {"thesis_code.switches.Q10", kString, "", "switch Q10"},
      {"thesis_code.switches.Q11", kString, "", "switch Q11"},
      {"thesis_code.switches.Q12", kString, "", "switch Q12"},
      {"thesis_code.switches.Q6_threshold", kNumber, "", "Q6's threshold (Q6 = threshold)"},
      {"thesis_code.switches.particles", kInteger, "", "grains the program releases"},
      {"thesis_code.switches.all_literal", kBoolean, "", "every switch at its literal value"},
      {"thesis_code.ed", kInteger, "sites", "the program's wear count (section 9)"},
      {"thesis_code.kk", kInteger, "sites", "sites deleted for rising above the surface"},
      {"thesis_code.sand_steps", kInteger, "", "completed sand steps"},
      {"thesis_code.metal_substeps", kInteger, "", "metal sub-steps taken (section 13)"},
      {"thesis_code.particles_released", kInteger, "", "grains released by the end"},
      {"thesis_code.t", kNumber, "program units", "the program's time at the end"},
      {"thesis_code.end", kString, "", "how the run ended: E1, E2 or step limit"},
      {"thesis_code.isolated_sites_whole_specimen", kInteger, "sites",
       "sites with all four bonds broken, anywhere (ed with Q5 = whole)"},
      {"thesis_code.cluster_sites", kInteger, "sites",
       "live sites cut off from the fixed boundary by broken bonds"},
      {"lattice.spacing_m", kNumber, "l0", "1: the program's unit length"},
      {"lattice.grains", kInteger, "", "grains the program releases"},
      {"wheel.speed_m_s", kNumber, "l0 per time unit", "the program's grain speed"},
      {"time.dt_s", kNumber, "time unit", "the program's step, 1/400"},
      {"diagnostics.ke_ie_ratio", kNumberOrNull, "", "null: the replica computes no energies"},
      {"diagnostics.speed_over_wave_speed", kNumberOrNull, "", "null, as ke_ie_ratio"},
      {"wear.count", kString, "", "how worn sites are counted (the program's ed, switch Q5)"},
      {"wear.cluster_sites", kInteger, "sites", "as thesis_code.cluster_sites"},
      {"wear.volume_loss_mm3", kNumber, "sites", "ed, under the column the sweeps read"},
      {"wear.volume_unit", kString, "", "sites (the program's ed)"},
  };
  k.insert(k.end(), own.begin(), own.end());
  return k;
}
} // namespace

const std::vector<JsonKey>& thesis_code_summary_keys() {
  static const std::vector<JsonKey> keys = declare_thesis_code();
  return keys;
}

const std::vector<JsonKey>& pressed_sand_summary_keys() {
  static const std::vector<JsonKey> keys = declare_pressed_sand();
  return keys;
}

std::string g65_summary_markdown() {
  return summary_markdown(g65_summary_keys());
}

std::vector<std::string> check_summary_keys(const nlohmann::json& summary, Preset preset) {
  return check_summary_keys(summary, g65_summary_keys(), preset);
}

std::vector<std::string> check_summary_keys(const nlohmann::json& summary,
                                            const std::vector<JsonKey>& keys, Preset preset) {
  return reports::check_json_keys(summary, keys, preset == Preset::thesis);
}

} // namespace msdm::runner
