#include "msdm_runner/summary_schema.hpp"

#include <fmt/format.h>
#include <map>
#include <set>

namespace msdm::runner {

namespace {

using json = nlohmann::json;

// The value types a key may hold.
constexpr std::string_view kString = "string", kNumber = "number", kInteger = "integer",
                           kBoolean = "boolean", kNumberOrNull = "number or null",
                           kIntegers = "integers", kStrings = "strings", kObject = "object",
                           kObjects = "array of objects";

bool has_type(const json& v, std::string_view type) {
  auto all = [&](auto pred) {
    if (!v.is_array())
      return false;
    for (const json& e : v)
      if (!pred(e))
        return false;
    return true;
  };
  if (type == kString)
    return v.is_string();
  if (type == kNumber)
    return v.is_number();
  if (type == kInteger)
    return v.is_number_integer();
  if (type == kBoolean)
    return v.is_boolean();
  if (type == kNumberOrNull)
    return v.is_number() || v.is_null();
  if (type == kIntegers)
    return all([](const json& e) { return e.is_number_integer(); });
  if (type == kStrings)
    return all([](const json& e) { return e.is_string(); });
  if (type == kObject)
    return v.is_object();
  if (type == kObjects)
    return all([](const json& e) { return e.is_object(); });
  return false;
}

// material_json()'s keys under 'prefix'.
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
  key("source", kString, "", "where the values come from");
}

std::vector<JsonKey> declare() {
  using S = KeyScope;
  std::vector<JsonKey> k = {
      {"tool", kString, "", "`msdm run`"},
      {"version", kString, "", "msdm version and commit"},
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
      {"calibration.depth_limit", kString, "", "the load reference: `surface` or `worn_surface`",
       S::physical},
      {"calibration.boundary", kString, "", "specimen sides and bottom: `fixed` or `absorbing`",
       S::physical},
      {"calibration.units", kString, "", "the thesis's normalised units", S::thesis},
      {"calibration.grain_load", kString, "", "the thesis's grain load formula", S::thesis},
      {"calibration.speed_l0_per_time", kNumber, "l0 per time unit", "grain speed", S::thesis},
      {"calibration.dt", kNumber, "time unit", "the thesis's time step", S::thesis},
      {"calibration.sand", kObject, "", "the sand grain material"},
  };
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
      {"seed", kInteger, "", "the run's seed"},
      {"wear_rate", kObject, "", "steady-state wear rate over the passes (msdm/wear_rate.hpp)"},
      {"wear_rate.rate", kNumber, "mm^3/m (thesis: sites/length)",
       "volume worn per sliding distance"},
      {"wear_rate.ci95_half", kNumberOrNull, "mm^3/m (thesis: sites/length)",
       "half-width of its 95 % interval (null: too few batches)"},
      {"wear_rate.unit", kString, "", "the rate's unit, in words"},
      {"wear_rate.passes", kInteger, "", "passes the estimate used"},
      {"wear_rate.run_in_passes", kInteger, "", "passes dropped as run-in (MSER)"},
      {"wear_rate.batches", kInteger, "", "batches of the batch-means interval"},
      {"wear_rate.stationary", kBoolean, "", "whether the passes after run-in look stationary"},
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
      {"timings_s", kObject, "s", "wall time of this invocation"},
      {"timings_s.total", kNumber, "s", "the whole run"},
      {"timings_s.per_pass", kNumber, "s", "total over grain passes"},
      {"files", kStrings, "", "the files the run wrote into its folder"},
  };
  k.insert(k.end(), more.begin(), more.end());
  return k;
}

std::string_view scope_text(KeyScope s) {
  switch (s) {
  case KeyScope::physical:
    return "physical";
  case KeyScope::thesis:
    return "thesis";
  case KeyScope::open:
    return "every (keys vary)";
  case KeyScope::every:
    break;
  }
  return "every";
}

} // namespace

const std::vector<JsonKey>& g65_summary_keys() {
  static const std::vector<JsonKey> keys = declare();
  return keys;
}

std::string g65_summary_markdown() {
  std::string md = "| key | type | unit | written by | meaning |\n|---|---|---|---|---|\n";
  for (const JsonKey& k : g65_summary_keys())
    md += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.path, k.type,
                      k.unit.empty() ? "-" : k.unit, scope_text(k.scope), k.meaning);
  return md;
}

std::vector<std::string> check_summary_keys(const nlohmann::json& summary, Preset preset) {
  std::map<std::string, const JsonKey*> declared;
  for (const JsonKey& k : g65_summary_keys())
    declared[k.path] = &k;
  const KeyScope other = preset == Preset::thesis ? KeyScope::physical : KeyScope::thesis;
  std::vector<std::string> problems;
  std::set<std::string> seen;
  std::vector<std::string> empty_arrays;
  auto visit = [&](auto&& self, const json& object, const std::string& prefix) -> void {
    for (const auto& [name, value] : object.items()) {
      const std::string path = prefix.empty() ? name : prefix + "." + name;
      const auto it = declared.find(path);
      if (it == declared.end()) {
        problems.push_back(fmt::format("{}: not declared", path));
        continue;
      }
      const JsonKey& key = *it->second;
      seen.insert(path);
      if (key.scope == other)
        problems.push_back(fmt::format("{}: declared for {} runs only", path, scope_text(other)));
      if (!has_type(value, key.type)) {
        problems.push_back(
            fmt::format("{}: is {}, declared {}", path, value.type_name(), key.type));
        continue;
      }
      if (key.scope == KeyScope::open)
        continue;
      if (value.is_object())
        self(self, value, path);
      else if (key.type == kObjects) {
        if (value.empty())
          empty_arrays.push_back(path + "[]");
        for (const json& element : value)
          self(self, element, path + "[]");
      }
    }
  };
  visit(visit, summary, "");
  for (const JsonKey& k : g65_summary_keys()) {
    if (seen.count(k.path) || k.scope == other)
      continue;
    bool under_empty = false;
    for (const std::string& e : empty_arrays)
      under_empty = under_empty || k.path.rfind(e, 0) == 0;
    if (!under_empty)
      problems.push_back(fmt::format("{}: declared but not written", k.path));
  }
  return problems;
}

} // namespace msdm::runner
