#include "msdm/case_spec.hpp"

#include "msdm/case_sections.hpp"
#include "msdm/toml_reader.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <stdexcept>

namespace msdm {

namespace fs = std::filesystem;

MaterialTable read_materials(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  MaterialTable out;
  out.file = path;
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    TomlReader top(root, path, "", 1);
    TomlReader r = top.table(name.c_str(), true);
    r.allow({"E_Pa", "sigma_y_Pa", "sigma_T_Pa", "eps_f", "eps_T", "rho_kg_m3", "poisson",
             "brittle", "hardness_HRC", "source"});
    Material m;
    m.name = name;
    m.brittle = r.boolean("brittle", false);
    m.E_Pa = r.number("E_Pa", Range::positive());
    m.rho_kg_m3 = r.number("rho_kg_m3", Range::positive());
    m.poisson = r.number("poisson", 0.3, Range::open(-1.0, 0.5, "an isotropic solid"));
    m.hardness_HRC = r.number("hardness_HRC", 0.0, Range::closed(0, 100));
    m.source = r.string("source", "");
    if (m.brittle) {
      m.eps_f = r.number("eps_f", Range::open_closed(0.0, 1.0));
      m.sigma_y_Pa = r.number("sigma_y_Pa", m.E_Pa * m.eps_f, Range::positive());
      m.sigma_T_Pa = r.number("sigma_T_Pa", m.sigma_y_Pa, Range::positive());
      m.eps_T = m.eps_f;
      if (r.has("eps_T"))
        r.fail("eps_T", "(given)", "a brittle material has no plastic branch; remove eps_T");
    } else {
      m.sigma_y_Pa = r.number("sigma_y_Pa", Range::positive());
      m.sigma_T_Pa = r.number("sigma_T_Pa", {m.sigma_y_Pa, INFINITY, false, false,
                                             "tensile strength may not be below yield"});
      const double eps_y = m.eps_y();
      m.eps_f = r.number("eps_f",
                         {eps_y, 10.0, true, false,
                          fmt::format("must exceed the yield strain sigma_y/E = {:.4g}", eps_y)});
      const double eps_T_min = m.sigma_T_Pa / m.E_Pa;
      m.eps_T = r.number("eps_T", m.eps_f,
                         {eps_T_min, 10.0, true, false,
                          fmt::format("must exceed sigma_T/E = {:.4g} so that the hardening "
                                      "slope stays below E",
                                      eps_T_min)});
      if (m.eps_T <= eps_T_min)
        r.fail("eps_f", fmt::format("{:g}", m.eps_f),
               fmt::format("used as eps_T, must exceed sigma_T/E = {:.4g}", eps_T_min));
    }
    out.by_name[name] = m;
  }
  return out;
}

std::string default_materials_path(const std::string& case_path) {
  return (fs::path(case_path).parent_path() / "materials.toml").string();
}

Material lookup_material(const MaterialTable& table, const TomlReader& r, const char* key,
                         const std::string& name) {
  auto it = table.by_name.find(name);
  if (it == table.by_name.end()) {
    std::string list;
    for (const auto& [n, m] : table.by_name)
      list += (list.empty() ? "" : ", ") + n;
    r.fail(key, "\"" + name + "\"", "not in " + table.file + "; known: " + list);
  }
  return it->second;
}

void read_lattice_section(const TomlReader& root, LatticeSpec& spec, int& refine,
                          double default_mass_scale, SurfaceRule default_surface) {
  TomlReader r = root.table("lattice", true);
  r.allow({"stencil", "plane", "spacing_m", "thickness_m", "refine", "mass_scale", "surface"});
  spec.surface = r.choice("surface", std::string(to_string(default_surface)),
                          {"node_based", "uniform"}) == "node_based"
                     ? SurfaceRule::node_based
                     : SurfaceRule::uniform;
  spec.stencil = r.choice("stencil", "moore", {"moore", "von_neumann"}) == "moore"
                     ? Stencil::moore
                     : Stencil::von_neumann;
  spec.plane = r.choice("plane", "stress", {"stress", "strain"}) == "stress" ? PlaneMode::stress
                                                                             : PlaneMode::strain;
  const double l0 = r.number("spacing_m", Range::closed(1e-9, 1e-2, "1 nm to 1 cm"));
  refine = int(r.integer("refine", 1, 1, 16, "each refinement multiplies every site count"));
  // The spacing as given: each problem divides it by 'refine' once, with its site counts
  // (apply_refinement), so that a swept refine and a [lattice] refine act alike.
  spec.l0_m = l0;
  // The thickness stays as given (a physical property of the specimen slice); the thesis's
  // t = l0 is the default at the unrefined spacing.
  spec.t_m = r.number("thickness_m", l0, Range::closed(1e-9, 1.0));
  spec.mass_scale = r.number("mass_scale", default_mass_scale, Range::closed(1e-6, 1e12));
}

void read_bond_law_section(const TomlReader& root, BondLawOptions& law) {
  TomlReader r = root.table("bond_law", false);
  r.allow({"plasticity", "yield", "fracture"});
  law.plasticity =
      r.choice("plasticity", "return_mapping", {"return_mapping", "thesis"}) == "return_mapping"
          ? Plasticity::return_mapping
          : Plasticity::thesis;
  law.yield = r.choice("yield", "tension_only", {"tension_only", "symmetric"}) == "tension_only"
                  ? YieldMode::tension_only
                  : YieldMode::symmetric;
  law.fracture =
      r.choice("fracture", "total_strain", {"total_strain", "plastic_strain"}) == "total_strain"
          ? FractureCriterion::total_strain
          : FractureCriterion::plastic_strain;
}

std::string resolve_materials_file(const TomlReader& root, const std::string& case_path) {
  const std::string mat_rel = root.string("materials", "");
  const std::string file =
      mat_rel.empty() ? default_materials_path(case_path)
                      : (fs::path(case_path).parent_path() / mat_rel).lexically_normal().string();
  if (!fs::exists(file))
    root.fail("materials", "\"" + file + "\"", "materials table not found");
  return file;
}

namespace {

Material lookup(const MaterialTable& table, const TomlReader& r, const char* key) {
  return lookup_material(table, r, key, r.string(key));
}

void read_solver(const TomlReader& root, PressedSandCase& c) {
  TomlReader r = root.table("solver", false);
  r.allow({"tolerance", "max_iterations", "dt_s", "dt_safety"});
  c.solver.tolerance = r.number("tolerance", 1e-8, Range::open(0.0, 1.0));
  c.solver.max_iterations = std::size_t(r.integer("max_iterations", 500000, 1, 1000000000));
  c.solver.dt_safety = r.number("dt_safety", 0.8, Range::open_closed(0.0, 1.0));
  if (r.has("dt_s")) {
    c.solver.dt_s = r.number("dt_s", Range::positive());
    c.dt_location = r.where("dt_s");
  }
}

// A [fem] choice read by its names.
template <class Choice>
Choice read_fem_choice(const TomlReader& r, const char* key, Choice fallback) {
  const std::vector<const char*>& names = fem_choice_names<Choice>();
  return fem_choice<Choice>(r.choice(key, to_string(fallback), names));
}

void read_fem(const TomlReader& root, FemSpec& f) {
  TomlReader r = root.table("fem", false);
  r.allow({"degree", "refine", "loading", "patch_profile", "constants", "load_steps",
           "newton_tolerance", "max_newton_iterations", "max_active_set_iterations",
           "linear_solver", "adaptive_cycles", "adaptive_fraction"});
  f.degree = int(r.integer("degree", 1, 1, 2, "Q1 or Q2 elements"));
  f.refine = int(r.integer("refine", 1, 1, 32, "elements per lattice spacing"));
  f.loading = read_fem_choice(r, "loading", FemLoading::grain);
  f.patch_profile = read_fem_choice(r, "patch_profile", PatchProfile::uniform);
  f.constants = read_fem_choice(r, "constants", FemConstants::material);
  f.load_steps = int(r.integer("load_steps", 1, 1, 10000));
  f.newton_tolerance = r.number("newton_tolerance", 1e-10, Range::open(0.0, 1e-2));
  f.max_newton_iterations = int(r.integer("max_newton_iterations", 50, 1, 10000));
  f.max_active_set_iterations = int(r.integer("max_active_set_iterations", 50, 1, 10000));
  f.linear_solver = read_fem_choice(r, "linear_solver", FemSolver::automatic);
  f.adaptive_cycles = int(r.integer("adaptive_cycles", 0, 0, 10, "refinement cycles"));
  f.adaptive_fraction = r.number("adaptive_fraction", 0.2, Range::open_closed(0.0, 1.0));
}

void read_pressed_sand(const TomlReader& root, const std::string& path, PressedSandCase& c) {
  root.allow(
      {"problem", "title", "materials", "lattice", "bond_law", "block", "grain", "solver", "fem"});
  c.file = path;
  c.title = root.string("title", "pressed sand");
  c.materials_file = resolve_materials_file(root, path);
  const MaterialTable table = read_materials(c.materials_file);

  read_lattice_section(root, c.lattice, c.refine, 1.0, SurfaceRule::node_based);
  read_bond_law_section(root, c.lattice.law);

  TomlReader block = root.table("block", true);
  block.allow({"material", "nx", "ny"});
  c.block_material = lookup(table, block, "material");
  c.lattice.l0_m /= c.refine;
  c.nx = int(block.integer("nx", 3, 100000)) * c.refine;
  c.ny = int(block.integer("ny", 2, 100000)) * c.refine;

  TomlReader grain = root.table("grain", true);
  grain.allow({"material", "n", "force_N", "guided"});
  c.grain_material = lookup(table, grain, "material");
  const int nx0 = c.nx / c.refine;
  const long n0 = grain.integer("n", 1, nx0 - 2,
                                "the grain must be narrower than the block minus its fixed sides");
  if ((nx0 - n0) % 2 != 0)
    grain.fail("n", std::to_string(n0),
               fmt::format("must have the parity of block.nx = {} so the grain sits centred on "
                           "lattice columns",
                           nx0));
  c.grain_n = int(n0) * c.refine;
  c.force_N = grain.number("force_N", Range::positive("the total push on the grain's top row"));
  c.grain_guided = grain.boolean("guided", true);

  read_solver(root, c);
  read_fem(root, c.fem);
}

} // namespace

std::string read_problem_kind(const std::string& path) {
  const toml::table root_table = parse_toml_file(path);
  TomlReader root(root_table, path, "", 1);
  return root.choice("problem", "", {"pressed_sand", "g65"});
}

namespace {
CaseFile read_case_impl(const std::string& path, const std::shared_ptr<toml::table>& resolved) {
  const toml::table root_table = parse_toml_file(path);
  TomlReader root(root_table, path, "", 1);
  root.record_into(resolved);
  CaseFile out;
  out.problem = root.choice("problem", "", {"pressed_sand", "g65"});
  if (out.problem == "g65")
    throw InputError(root.where("problem"), "problem", "\"g65\"",
                     "a pressed-sand case here; g65 cases are read by read_g65_case");
  read_pressed_sand(root, path, out.pressed_sand);
  std::ostringstream js;
  js << toml::json_formatter{root_table};
  out.pressed_sand.toml_json = js.str();
  return out;
}
} // namespace

CaseFile read_case(const std::string& path) {
  return read_case_impl(path, nullptr);
}

std::string resolved_case_toml(const std::string& path) {
  auto resolved = std::make_shared<toml::table>();
  const CaseFile f = read_case_impl(path, resolved);
  resolved->insert_or_assign("materials", fs::absolute(f.pressed_sand.materials_file).string());
  std::ostringstream os;
  os << toml::toml_formatter{*resolved};
  return os.str() + "\n";
}

template <> const std::vector<const char*>& fem_choice_names<FemLoading>() {
  static const std::vector<const char*> names{"grain", "punch", "patch"};
  return names;
}
template <> const std::vector<const char*>& fem_choice_names<PatchProfile>() {
  static const std::vector<const char*> names{"uniform", "elliptical"};
  return names;
}
template <> const std::vector<const char*>& fem_choice_names<FemConstants>() {
  static const std::vector<const char*> names{"material", "lattice"};
  return names;
}
template <> const std::vector<const char*>& fem_choice_names<FemSolver>() {
  static const std::vector<const char*> names{"auto", "direct", "amg"};
  return names;
}

const char* to_string(FemLoading c) {
  return fem_choice_names<FemLoading>().at(std::size_t(c));
}
const char* to_string(PatchProfile c) {
  return fem_choice_names<PatchProfile>().at(std::size_t(c));
}
const char* to_string(FemConstants c) {
  return fem_choice_names<FemConstants>().at(std::size_t(c));
}
const char* to_string(FemSolver c) {
  return fem_choice_names<FemSolver>().at(std::size_t(c));
}

template <class Choice> Choice fem_choice(const std::string& name) {
  const std::vector<const char*>& names = fem_choice_names<Choice>();
  std::string list;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (name == names[k])
      return Choice(k);
    list += (list.empty() ? "" : ", ") + std::string(names[k]);
  }
  throw std::invalid_argument("'" + name + "' is not one of " + list);
}
template FemLoading fem_choice<FemLoading>(const std::string&);
template PatchProfile fem_choice<PatchProfile>(const std::string&);
template FemConstants fem_choice<FemConstants>(const std::string&);
template FemSolver fem_choice<FemSolver>(const std::string&);

} // namespace msdm
