#include "msdm/g65_case.hpp"

#include "msdm/absorbing_layer.hpp"

#include "msdm/case_sections.hpp"
#include "msdm/microstructure.hpp"
#include "msdm/toml_reader.hpp"
#include "msdm/wheel_load.hpp"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace msdm {

namespace {

// The thesis code's normalized units (model.md section 6): l0 = t = 1, moduli and stresses in
// units of 100 GPa, metal site mass 0.07547 x density in g/cm^3.
constexpr double kThesisStressUnit_Pa = 100e9;
constexpr double kThesisMassPerDensity = 0.07547; // site mass per g/cm^3

Material thesis_units(const Material& m) {
  Material t = m;
  t.E_Pa = m.E_Pa / kThesisStressUnit_Pa;
  t.sigma_y_Pa = m.sigma_y_Pa / kThesisStressUnit_Pa;
  t.sigma_T_Pa = m.sigma_T_Pa / kThesisStressUnit_Pa;
  t.eps_T = m.eps_f; // the code's plastic slope (sigma_T - sigma_y)/(eps_f - eps_y)
  t.rho_kg_m3 = kThesisMassPerDensity * m.rho_kg_m3 / 1000.0;
  return t;
}

Material thesis_sand() {
  Material s;
  s.name = "thesis_sand";
  s.E_Pa = 0.7;    // 70 GPa
  s.eps_f = 0.033; // fracture at bond length 1.033
  s.sigma_y_Pa = s.E_Pa * s.eps_f;
  s.sigma_T_Pa = s.sigma_y_Pa;
  s.eps_T = s.eps_f;
  s.brittle = true;
  s.rho_kg_m3 = 0.3; // site mass 0.3
  s.poisson = 0.17;
  s.source = "thesis code (appendix): sand site mass 0.3, modulus 0.7, fracture at 1.033";
  return s;
}

// Keys that may be swept, each read by the same function for a single value and for every
// item of a sweep array, so the two are validated identically.
// The reader is handed the key's name, so the name is written once, in the table below.
using KeyReader =
    std::function<void(const TomlReader&, const char* key, G65Case&, std::string& material)>;

struct SweepKey {
  const char* name;
  bool physical, thesis; // the presets that accept it (thesis_code: as thesis)
  KeyReader read;
};

const std::vector<SweepKey>& sweep_keys() {
  static const std::vector<SweepKey> keys = {
      {"material", true, true,
       [](const TomlReader& r, const char* key, G65Case&, std::string& m) { m = r.string(key); }},
      {"load_N", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.load_N = r.number(key, c.load_N, Range::positive("normal load of the wheel"));
       }},
      {"relative_load", false, true,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.relative_load = r.number(key, c.relative_load,
                                    Range::open_closed(0.0, 3.5, "the thesis code's range"));
       }},
      {"speed_m_s", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.speed_m_s = r.number(key, c.speed_m_s,
                                Range::closed(0.01, 100.0, "sliding speed of the wheel rim"));
       }},
      {"seed", true, true,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.seed = std::uint64_t(r.integer(key, long(c.seed), 0, 1L << 62));
       }},
      {"dt_factor", true, true,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.dt_factor = r.number(key, c.dt_factor,
                                Range::open_closed(0.0, 1.0, "multiplies the chosen time step"));
       }},
      {"reinforcement_fraction", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.reinforcement_fraction =
             r.number(key, c.reinforcement_fraction,
                      Range::closed(0.0, 0.6, "area fraction of the particles"));
       }},
      {"reinforcement_sites", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.reinforcement_sites =
             int(r.integer(key, c.reinforcement_sites, 1, 100, "particle edge in sites"));
       }},
      {"interface_strength_Pa", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         const double none = -1.0;
         const double v =
             r.number(key, none, Range::closed(-1.0, 1e12, "-1: no interface criterion"));
         if (v != none && v <= 0.0)
           r.fail(key, fmt::format("{:g}", v), "an interface strength is > 0 Pa (or -1: none)");
         c.lattice.interface_strength_Pa = v == none ? kNever : v;
       }},
      {"mass_scale", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.lattice.mass_scale = r.number(key, c.lattice.mass_scale,
                                         Range::closed(1e-6, 1e12, "factor on every site mass"));
       }},
      {"boundary", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         const bool absorbing =
             r.choice(key, c.boundary == SpecimenBoundary::absorbing ? "absorbing" : "fixed",
                      {"fixed", "absorbing"}) == "absorbing";
         c.boundary = absorbing ? SpecimenBoundary::absorbing : SpecimenBoundary::fixed;
         c.absorbing_layer_sites = absorbing ? AbsorbingLayerShape{}.sites : 0;
       }},
      {"sides", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.sides = r.choice(key, to_string(c.sides), {"fixed", "periodic"}) == "periodic"
                       ? SpecimenSides::periodic
                       : SpecimenSides::fixed;
       }},
      {"entry_spread_spacings", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.entry_spread_spacings =
             r.number(key, c.entry_spread_spacings,
                      Range::closed(0.0, 1e5,
                                    "spacings past the first free column over which grains start; "
                                    "below nx - 3 - grain_sites"));
       }},
      {"refine", true, false,
       [](const TomlReader& r, const char* key, G65Case& c, std::string&) {
         c.refine = int(r.integer(key, c.refine, 1, 8, "lattice spacing divided by it"));
       }},
  };
  return keys;
}

const SweepKey* find_key(const std::string& name) {
  for (const SweepKey& k : sweep_keys())
    if (name == k.name)
      return &k;
  return nullptr;
}

// A sweepable key read as a single value; a name not in the table is a programming error.
void read_key(const char* name, const TomlReader& r, G65Case& c, std::string& material) {
  const SweepKey* k = find_key(name);
  if (!k)
    throw std::logic_error(std::string("g65 case: '") + name + "' is not in sweep_keys()");
  k->read(r, k->name, c, material);
}

void read_physical(const TomlReader& root, G65Case& c, std::string& material) {
  root.allow({"problem", "title", "preset", "materials", "lattice", "bond_law", "specimen", "sand",
              "wheel", "wear", "run", "output", "sweep"});
  // The physical preset's defaults are the numerics the issue-14 studies chose (docs/g65.md,
  // "The quasi-static limit"): mass scale 250 (the largest whose steady wear rate the next
  // halving leaves within its uncertainty), node-based surfaces (issue 17), the absorbing
  // boundary and the load reference on the worn surface. Cases that keep the thesis-era
  // numerics (the main job's screening sweeps) name them.
  read_lattice_section(root, c.lattice, c.refine, 250.0, SurfaceRule::node_based);
  read_bond_law_section(root, c.lattice.law);

  TomlReader sp = root.table("specimen", true);
  sp.allow({"material", "nx", "ny", "boundary", "sides", "reinforcement", "reinforcement_fraction",
            "reinforcement_sites", "microstructure_seed", "interface_strength_Pa"});
  read_key("material", sp, c, material);
  // "contact": as wide as the wheel's contact at the case's load, sized once the wheel is read.
  c.nx_spans_contact = sp.holds_string("nx");
  if (c.nx_spans_contact)
    sp.choice("nx", "contact", {"contact"});
  else
    c.nx = int(sp.integer("nx", 109, 8, 100000, "or \"contact\": as wide as the wheel's contact"));
  c.ny = int(sp.integer("ny", 57, 4, 100000));
  c.boundary = SpecimenBoundary::absorbing;
  c.absorbing_layer_sites = AbsorbingLayerShape{}.sites;
  read_key("boundary", sp, c, material);
  read_key("sides", sp, c, material);
  c.reinforcement.name = sp.string("reinforcement", "");
  read_key("reinforcement_fraction", sp, c, material);
  read_key("reinforcement_sites", sp, c, material);
  if (sp.has("interface_strength_Pa"))
    read_key("interface_strength_Pa", sp, c, material);
  c.microstructure_seed = sp.integer("microstructure_seed", -1, -1, 1L << 62, "-1: the run seed");
  if (c.reinforcement_fraction > 0.0 && c.reinforcement.name.empty())
    sp.fail("reinforcement_fraction", fmt::format("{:g}", c.reinforcement_fraction),
            "needs specimen.reinforcement (the particles' material)");

  TomlReader sa = root.table("sand", false);
  sa.allow({"material", "grain_sites", "grains"});
  c.grain_n = int(sa.integer("grain_sites", 3, 1, 100, "edge of a square grain in sites"));
  // One grain body serves every pass, so the bound is only the pass records' size.
  c.grains = int(sa.integer("grains", 6, 1, 100000, "grains passing one after another"));
  c.sand.name = sa.string("material", "silica_sand");

  TomlReader w = root.table("wheel", false);
  w.allow({"radius_m", "width_m", "rubber_E_Pa", "load_N", "speed_m_s", "load_sharing",
           "depth_limit", "entry_ramp_spacings", "entry_spread_spacings", "drive", "friction"});
  c.wheel_radius_m = w.number("radius_m", c.wheel_radius_m, Range::closed(1e-3, 10.0));
  c.wheel_width_m = w.number("width_m", c.wheel_width_m, Range::closed(1e-4, 1.0));
  c.rubber_E_Pa = w.number("rubber_E_Pa", c.rubber_E_Pa, Range::closed(1e5, 1e9));
  read_key("load_N", w, c, material);
  read_key("speed_m_s", w, c, material);
  c.load_sharing = w.number("load_sharing", c.load_sharing,
                            Range::closed(1e-3, 1e9, "grain footprints of pressure per grain"));
  const std::string depth =
      w.choice("depth_limit", "worn_surface", {"surface", "none", "bands", "worn_surface"});
  for (DepthLimit d :
       {DepthLimit::surface, DepthLimit::none, DepthLimit::bands, DepthLimit::worn_surface})
    if (depth == to_string(d))
      c.depth_limit = d;
  // The physical preset's grain enters a window of a contact that is wider than the specimen,
  // already under most of its peak load; raising that load over the first 20 spacings stands for
  // the load a real grain gains as it travels in from the contact's edge (docs/decisions.md,
  // "How a grain enters and what the rubber holds").
  c.entry_ramp_spacings = w.number(
      "entry_ramp_spacings", kPhysicalEntryRampSpacings,
      Range::closed(0.0, 1e4, "wheel travel, in spacings, over which a grain's load rises"));
  // A real grain is caught where the gap under the rubber closes to its size, which its size and
  // shape spread; the default 0 starts every grain at the same place (docs/decisions.md).
  read_key("entry_spread_spacings", w, c, material);
  std::vector<const char*> drives;
  for (GrainDrive d : kGrainDrives)
    drives.push_back(to_string(d));
  const std::string drive = w.choice("drive", "friction_row", drives);
  for (GrainDrive d : kGrainDrives)
    if (drive == to_string(d))
      c.drive = d;
  const bool frictional = c.drive == GrainDrive::friction || c.drive == GrainDrive::friction_row;
  if (w.has("friction") && !frictional)
    w.fail("friction", w.shown("friction"),
           "applies to drive = \"friction\" or \"friction_row\" only; this case's drive is \"" +
               drive + "\"");
  if (frictional) // read (and dumped) with its drag only
    c.drag_friction = w.number("friction", c.drag_friction,
                               Range::closed(0.0, 10.0, "rubber-on-grain friction coefficient"));
}

void read_thesis(const TomlReader& root, G65Case& c, std::string& material) {
  // Everything not listed is fixed by the preset (model.md section 6).
  root.allow({"problem", "title", "preset", "materials", "lattice", "bond_law", "specimen", "wheel",
              "wear", "run", "output", "sweep"});
  c.lattice.stencil = Stencil::von_neumann;
  c.lattice.plane = PlaneMode::stress;
  c.lattice.l0_m = 1.0;
  c.lattice.t_m = 1.0;
  c.lattice.mass_scale = 1.0;
  c.lattice.law = {Plasticity::thesis, YieldMode::tension_only, FractureCriterion::total_strain};
  // Two of the preset's choices may be changed (the validation ladder steps through them): the
  // stencil and the plasticity update.
  TomlReader lat = root.table("lattice", false);
  lat.allow({"stencil"});
  if (lat.choice("stencil", "von_neumann", {"von_neumann", "moore"}) == "moore")
    c.lattice.stencil = Stencil::moore;
  TomlReader law = root.table("bond_law", false);
  law.allow({"plasticity"});
  if (law.choice("plasticity", "thesis", {"thesis", "return_mapping"}) == "return_mapping")
    c.lattice.law.plasticity = Plasticity::return_mapping;
  c.sand = thesis_sand();
  c.grain_n = 3;
  c.grains = 6;
  c.speed_m_s = 8.0; // lattice units per time unit: 0.02 l0 per step
  c.dt_s = 1.0 / 400.0;
  c.depth_limit = DepthLimit::bands;
  c.wear_count = WearCount::isolated_sites;
  c.remove_above_surface = true;

  TomlReader sp = root.table("specimen", true);
  sp.allow({"material", "nx", "ny"});
  read_key("material", sp, c, material);
  c.nx = int(sp.integer("nx", 109, 8, 100000));
  c.ny = int(sp.integer("ny", 57, 4, 100000));
  TomlReader w = root.table("wheel", false);
  w.allow({"relative_load"});
  read_key("relative_load", w, c, material);
}

// The replica of the thesis's program: its set-up is fixed (109 x 57 sites, 3 x 3 grains, its
// units), so only the material, the relative load and the switches are read.
void read_thesis_code(const TomlReader& root, G65Case& c, std::string& material) {
  root.allow({"problem", "title", "preset", "materials", "specimen", "wheel", "thesis_code",
              "output", "sweep"});
  c.lattice.stencil = Stencil::von_neumann;
  c.lattice.l0_m = 1.0;
  c.lattice.t_m = 1.0;
  c.sand = thesis_sand();
  c.grain_n = 3;
  c.dt_s = 1.0 / 400.0;
  c.speed_m_s = 8.0;
  c.wear_count = WearCount::isolated_sites;
  c.remove_above_surface = true;
  TomlReader sp = root.table("specimen", true);
  sp.allow({"material"});
  read_key("material", sp, c, material);
  TomlReader w = root.table("wheel", false);
  w.allow({"relative_load"});
  read_key("relative_load", w, c, material);

  TomlReader q = root.table("thesis_code", false);
  const std::vector<SwitchInfo>& info = thesis_code_switch_info();
  std::vector<const char*> keys;
  for (const SwitchInfo& k : info)
    keys.push_back(k.key);
  keys.push_back("Q6_threshold");
  keys.push_back("particles");
  q.allow(keys);
  for (std::size_t k = 0; k < info.size(); ++k) {
    if (!q.has(info[k].key))
      continue;
    const std::string v = q.string(info[k].key);
    if (!set_switch(c.thesis_code, k, v)) {
      std::string list;
      for (const char* a : info[k].values)
        list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
      q.fail(info[k].key, "\"" + v + "\"", "must be one of " + list + " (" + info[k].what + ")");
    }
  }
  c.thesis_code.q6_threshold =
      q.number("Q6_threshold", c.thesis_code.q6_threshold,
               Range::open_closed(0.0, 1000.0, "spacings above the surface (Q6 = \"threshold\")"));
  c.thesis_code.particles =
      int(q.integer("particles", c.thesis_code.particles, 1, 1000, "sand particles (Q11)"));
  if (c.thesis_code.q11 == ThesisCodeSwitches::Release::sequential &&
      c.thesis_code.q1 == ThesisCodeSwitches::Scope::local)
    q.fail("Q11", "\"sequential\"",
           "needs Q1 = \"global\" (with the literal scope every pass acts through particle 1)");
  c.grains = c.thesis_code.particles;
}

void read_common(const TomlReader& root, G65Case& c) {
  TomlReader wr = root.table("wear", false);
  wr.allow({"count", "remove_above_surface", "interval_steps"});
  if (wr.has("count"))
    c.wear_count = wr.choice("count", "clusters", {"clusters", "isolated_sites"}) == "clusters"
                       ? WearCount::clusters
                       : WearCount::isolated_sites;
  c.remove_above_surface = wr.boolean("remove_above_surface", c.remove_above_surface);
  c.wear_interval_steps = int(wr.integer("interval_steps", c.wear_interval_steps, 1, 1000000,
                                         "steps between connected-component wear counts"));

  TomlReader run = root.table("run", false);
  run.allow({"dt_s", "dt_safety", "dt_factor", "seed", "max_steps_per_pass"});
  if (run.has("dt_s")) {
    c.dt_s = run.number("dt_s", Range::positive());
    c.dt_location = run.where("dt_s");
  }
  c.dt_safety = run.number("dt_safety", c.dt_safety, Range::open_closed(0.0, 1.0));
  std::string unused;
  read_key("dt_factor", run, c, unused);
  read_key("seed", run, c, unused);
  c.max_steps_per_pass =
      std::size_t(run.integer("max_steps_per_pass", long(c.max_steps_per_pass), 1, 1L << 40));

  TomlReader out = root.table("output", false);
  out.allow({"movie_pass", "frames_per_pass", "checkpoint_every_steps"});
  c.movie_pass = int(out.integer("movie_pass", 0, 0, c.grains, "the pass to animate, 0: none"));
  c.frames_per_pass = int(out.integer("frames_per_pass", 40, 2, 100000));
  c.checkpoint_every = out.integer("checkpoint_every_steps", 0, 0, 1L << 40, "0: none");
}

// The replica has no time step, seed or wear interval to choose: only its movie.
void read_replica_output(const TomlReader& root, G65Case& c) {
  TomlReader out = root.table("output", false);
  out.allow({"movie", "frames"});
  c.movie_pass = out.boolean("movie", false) ? 1 : 0;
  c.frames_per_pass = int(out.integer("frames", 40, 2, 100000, "frames of the run's movie"));
}

// Geometry and materials once every value is known: refinement, materials by name (in the
// thesis units for the thesis preset), and the checks that need several keys at once.
void finalize(G65Case& c, const MaterialTable& table, const TomlReader& where,
              const std::string& material) {
  if (c.preset == Preset::thesis_code) {
    // The replica derives its own input line from the tensile data (SI), as section 2 says.
    c.specimen = lookup_material(table, where, "material", material);
    const double ad = double(round_half_away(29.0 * std::sqrt(c.relative_load)));
    if (2 * ad > ThesisCodeReplica::NXm)
      throw InputError(where.where("material"), "wheel.relative_load",
                       fmt::format("{:g}", c.relative_load),
                       "the program refuses: \"this is an error, Please reduce the value of Cd\" "
                       "(2 round(29 sqrt(L)) > 109)");
  } else if (c.preset == Preset::thesis) {
    c.specimen = thesis_units(lookup_material(table, where, "material", material));
    const int half = int(std::lround(29.0 * std::sqrt(c.relative_load)));
    if (half > (c.nx - 1) / 2)
      throw InputError(where.where("material"), "wheel.relative_load",
                       fmt::format("{:g}", c.relative_load),
                       fmt::format("the contact half-width round(29 sqrt(L)) = {} sites exceeds "
                                   "half the specimen ({} sites); the thesis code refuses too",
                                   half, (c.nx - 1) / 2));
  } else {
    c.specimen = lookup_material(table, where, "material", material);
    const std::string sand_name = c.sand.name;
    c.sand = lookup_material(table, where, "material", sand_name);
    if (c.nx_spans_contact) // at this run's load (a swept one included), before refinement
      c.nx = contact_spanning_nx(c);
    // The last grain to start must still have a path to slide (the pass ends when its leading
    // column reaches the fixed right column, nx - 2 - grain_sites spacings from the start).
    if (c.entry_spread_spacings > 0.0 && c.entry_spread_spacings >= c.nx - 3.0 - c.grain_n)
      throw InputError(where.where("material"), "wheel.entry_spread_spacings",
                       fmt::format("{:g}", c.entry_spread_spacings),
                       fmt::format("must be below nx - 3 - grain_sites = {} for this specimen "
                                   "(nx {}, grain_sites {}): a grain must have a path to slide",
                                   c.nx - 3 - c.grain_n, c.nx, c.grain_n));
    if (c.sides == SpecimenSides::periodic && c.entry_spread_spacings > 0.0)
      throw InputError(where.where("material"), "wheel.entry_spread_spacings",
                       fmt::format("{:g}", c.entry_spread_spacings),
                       "must be 0 with specimen.sides = \"periodic\": every grain starts at its "
                       "own place along the period already");
    if (c.sides == SpecimenSides::periodic && c.nx < 4 * c.grain_n + 8)
      throw InputError(where.where("material"), "specimen.nx", fmt::format("{}", c.nx),
                       fmt::format("must be at least 4 grain_sites + 8 = {} with specimen.sides = "
                                   "\"periodic\": a grain and its contact reach must fit in "
                                   "half the period",
                                   4 * c.grain_n + 8));
    c.lattice.l0_m /= c.refine;
    c.nx *= c.refine;
    c.ny *= c.refine;
    c.grain_n *= c.refine;
    c.reinforcement_sites *= c.refine;
    c.absorbing_layer_sites *= c.refine;
    if (c.reinforcement_fraction > 0.0) {
      c.reinforcement = lookup_material(table, where, "reinforcement", c.reinforcement.name);
      try {
        place_particles(c.nx, c.ny, c.reinforcement_sites, c.reinforcement_fraction,
                        microstructure_seed(c));
      } catch (const std::invalid_argument& e) {
        throw InputError(where.where("reinforcement_fraction"), "specimen.reinforcement_fraction",
                         fmt::format("{:g}", c.reinforcement_fraction), e.what());
      }
    }
  }
  if (c.grain_n + 2 > c.nx)
    throw InputError(where.where("material"), "sand.grain_sites", std::to_string(c.grain_n),
                     "the grain must be narrower than the specimen");
}

std::string value_text(const toml::table& item) {
  std::ostringstream os;
  item.cbegin()->second.visit([&](auto&& v) {
    if constexpr (toml::is_string<decltype(v)>)
      os << v.get();
    else if constexpr (toml::is_floating_point<decltype(v)>)
      os << fmt::format("{:g}", v.get());
    else
      os << v;
  });
  return os.str();
}

} // namespace

namespace {
std::string material_text(const Material& m) {
  return fmt::format("{}:{:a}:{:a}:{:a}:{:a}:{:a}:{:a}:{:a}:{}:{:a}", m.name, m.E_Pa, m.sigma_y_Pa,
                     m.sigma_T_Pa, m.eps_f, m.eps_T, m.rho_kg_m3, m.poisson, int(m.brittle),
                     m.hardness_HRC);
}
} // namespace

const char* to_string(GrainDrive d) {
  switch (d) {
  case GrainDrive::kinematic:
    return "kinematic";
  case GrainDrive::friction:
    return "friction";
  case GrainDrive::friction_row:
    return "friction_row";
  case GrainDrive::guided:
    return "guided";
  case GrainDrive::velocity_reset:
    break;
  }
  return "velocity_reset";
}

const char* to_string(DepthLimit d) {
  switch (d) {
  case DepthLimit::surface:
    return "surface";
  case DepthLimit::none:
    return "none";
  case DepthLimit::bands:
    return "bands";
  case DepthLimit::worn_surface:
    return "worn_surface";
  }
  return "?";
}

const char* to_string(Preset p) {
  switch (p) {
  case Preset::physical:
    return "physical";
  case Preset::thesis:
    return "thesis";
  case Preset::thesis_code:
    return "thesis_code";
  }
  return "?";
}

const char* to_string(SpecimenBoundary b) {
  return b == SpecimenBoundary::absorbing ? "absorbing" : "fixed";
}

const char* to_string(SpecimenSides s) {
  return s == SpecimenSides::periodic ? "periodic" : "fixed";
}

std::vector<std::string> g65_sweep_key_names() {
  std::vector<std::string> names;
  for (const SweepKey& k : sweep_keys())
    names.push_back(k.name);
  return names;
}

std::string canonical_case_text(const G65Case& c) {
  // Reminders that a new field needs a place below (sizes on this platform, x86-64 libstdc++).
  static_assert(sizeof(Material) == 136, "Material changed: update material_text()");
  static_assert(sizeof(LatticeSpec) == 56, "LatticeSpec changed: update canonical_case_text()");
  static_assert(sizeof(G65Case) == 864, "G65Case changed: update canonical_case_text()");
  const LatticeSpec& l = c.lattice;
  const ThesisCodeSwitches& q = c.thesis_code;
  std::string switches;
  for (std::size_t k = 0; k < thesis_code_switch_info().size(); ++k)
    switches += switch_value(q, k) + ",";
  return fmt::format(
      "preset={}|lattice={},{},{:a},{:a},{:a},{},{},{},{:a},{}|refine={}|specimen={}|sand={}|"
      "reinforcement={}|sites={}x{}|grain={}|grains={}|fraction={:a}|particle_sites={}|"
      "microstructure_seed={}|wheel={:a},{:a},{:a},{:a},{:a},{:a},{:a}|depth={}|wear={},{},{}|"
      "dt={:a},{:a},{:a}|seed={}|max_steps={}|thesis_code={}{:a},{}|boundary={},{}{}{}{}{}",
      to_string(c.preset), int(l.stencil), int(l.plane), l.l0_m, l.t_m, l.mass_scale,
      int(l.law.plasticity), int(l.law.yield), int(l.law.fracture), l.interface_strength_Pa,
      int(l.surface), c.refine, material_text(c.specimen), material_text(c.sand),
      c.reinforcement_fraction > 0.0 ? material_text(c.reinforcement) : std::string("none"), c.nx,
      c.ny, c.grain_n, c.grains, c.reinforcement_fraction, c.reinforcement_sites,
      microstructure_seed(c), c.wheel_radius_m, c.wheel_width_m, c.rubber_E_Pa, c.load_N,
      c.speed_m_s, c.load_sharing, c.relative_load, int(c.depth_limit), int(c.wear_count),
      int(c.remove_above_surface), c.wear_interval_steps, c.dt_s, c.dt_safety, c.dt_factor, c.seed,
      c.max_steps_per_pass, switches, q.q6_threshold, q.particles, int(c.boundary),
      c.absorbing_layer_sites,
      // Only when set, so a case without a ramp keeps the text (and checkpoints) it had before.
      c.entry_ramp_spacings > 0.0 ? fmt::format("|entry_ramp={:a}", c.entry_ramp_spacings)
                                  : std::string(),
      c.entry_spread_spacings > 0.0 ? fmt::format("|entry_spread={:a}", c.entry_spread_spacings)
                                    : std::string(),
      c.sides == SpecimenSides::periodic ? std::string("|sides=periodic") : std::string(),
      c.drive == GrainDrive::velocity_reset ? std::string()
      : c.drive == GrainDrive::friction     ? fmt::format("|drive=friction,{:a}", c.drag_friction)
      : c.drive == GrainDrive::friction_row
          ? fmt::format("|drive=friction_row,{:a}", c.drag_friction)
          : fmt::format("|drive={}", to_string(c.drive)));
}

std::uint64_t microstructure_seed(const G65Case& c) {
  return c.microstructure_seed >= 0 ? std::uint64_t(c.microstructure_seed) : c.seed;
}

namespace {
void apply_override(toml::table& root, const std::string& path, const CaseOverride& o) {
  toml::table* t = &root;
  std::string key = o.key;
  for (std::size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1)) {
    const std::string part = key.substr(0, dot);
    if (!t->contains(part))
      t->insert(part, toml::table{});
    t = (*t)[part].as_table();
    if (!t)
      throw InputError({path, 0}, o.key, o.value_toml, "an override needs a table at " + part);
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value_toml);
  } catch (const toml::parse_error& e) {
    throw InputError({path, 0}, o.key, o.value_toml, "an override must be a TOML value");
  }
  t->insert_or_assign(key, *parsed["v"].node());
}
} // namespace

namespace {
G65File read_g65_impl(const std::string& path, const std::vector<CaseOverride>& overrides,
                      const std::shared_ptr<toml::table>& resolved) {
  toml::table root_table = parse_toml_file(path);
  for (const CaseOverride& o : overrides)
    apply_override(root_table, path, o);
  TomlReader root(root_table, path, "", 1);
  root.record_into(resolved);
  root.choice("problem", "", {"g65"});
  G65File f;
  G65Case& c = f.base;
  c.file = path;
  const std::string preset =
      root.choice("preset", "physical", {"physical", "thesis", "thesis_code"});
  c.preset = preset == "thesis"        ? Preset::thesis
             : preset == "thesis_code" ? Preset::thesis_code
                                       : Preset::physical;
  c.title = root.string("title", "rubber-wheel abrasion");
  c.materials_file = resolve_materials_file(root, path);
  const MaterialTable table = read_materials(c.materials_file);

  std::string material;
  if (c.preset == Preset::thesis)
    read_thesis(root, c, material);
  else if (c.preset == Preset::thesis_code)
    read_thesis_code(root, c, material);
  else
    read_physical(root, c, material);
  if (c.preset == Preset::thesis_code)
    read_replica_output(root, c);
  else
    read_common(root, c);
  if (c.dt_s > 0.0 && c.dt_location.file.empty())
    c.dt_location = {path, 0};

  std::ostringstream js;
  js << toml::json_formatter{root_table};
  c.toml_json = std::make_shared<const std::string>(js.str());

  // The sweep: the Cartesian product of its arrays, keys in alphabetical order (the last varies
  // fastest).
  TomlReader sw = root.table("sweep", false);
  struct Axis {
    const SweepKey* key;
    std::vector<TomlReader::ArrayItem> items;
  };
  std::vector<Axis> axes;
  std::vector<const char*> allowed{"relative_to"};
  for (const SweepKey& k : sweep_keys())
    allowed.push_back(k.name);
  static const toml::table no_sweep;
  const toml::table* sweep_table = root_table["sweep"].as_table();
  for (const auto& [k, node] : sweep_table ? *sweep_table : no_sweep) {
    const std::string name(k.str());
    if (name == "relative_to")
      continue;
    const SweepKey* key = find_key(name);
    std::string list;
    for (const char* a : allowed)
      list += (list.empty() ? "" : ", ") + std::string(a);
    if (!key)
      sw.fail(name.c_str(), "(unknown key)", "not a sweepable key; allowed: " + list);
    if ((c.preset != Preset::physical && !key->thesis) ||
        (c.preset == Preset::physical && !key->physical) ||
        (c.preset == Preset::thesis_code && std::string(key->name) != "material" &&
         std::string(key->name) != "relative_load"))
      sw.fail(name.c_str(), "(given)",
              fmt::format("not used by preset = \"{}\"", to_string(c.preset)));
    axes.push_back({key, sw.array_items(key->name)});
  }
  f.relative_to = sw.string("relative_to", "max");
  f.has_sweep = !axes.empty();
  for (const Axis& a : axes)
    f.sweep_keys.push_back(a.key->name);

  std::size_t total = 1;
  for (const Axis& a : axes)
    total *= a.items.size();
  std::unordered_set<std::string> names; // 10^5 runs: no quadratic search for repeats
  for (std::size_t r = 0; r < total; ++r) {
    SweepRun run;
    run.c = c;
    std::string mat = material;
    std::size_t rest = r;
    std::vector<std::size_t> idx(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) { // the last key varies fastest
      idx[a] = rest % axes[a].items.size();
      rest /= axes[a].items.size();
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const TomlReader::ArrayItem& item = axes[a].items[idx[a]];
      axes[a].key->read(sw.item_reader(item), axes[a].key->name, run.c, mat);
      run.values.emplace_back(axes[a].key->name, value_text(item.table));
    }
    finalize(run.c, table, root.table("specimen", true), mat);
    for (const auto& [k, v] : run.values)
      run.name += (run.name.empty() ? "" : "_") + k + "-" + v;
    if (run.name.empty())
      run.name = "run";
    // A run's folder is one path component: anything but letters, digits, '.', '-' and '_'
    // becomes '_' (a material named "x/../../y" must not write outside --out).
    for (char& ch : run.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_'))
        ch = '_';
    if (run.name == "." || run.name == "..")
      run.name = "run" + run.name;
    if (!names.insert(run.name).second)
      sw.fail(axes.empty() ? "sweep" : axes.front().key->name, "(" + run.name + ")",
              "two runs of the sweep would share the folder '" + run.name +
                  "': its values repeat or print alike (give distinct values)");
    f.runs.push_back(std::move(run));
  }
  if (f.relative_to != "max") {
    bool found = false;
    for (const SweepRun& r : f.runs)
      found = found || r.name == f.relative_to;
    if (!found)
      sw.fail("relative_to", "\"" + f.relative_to + "\"", "\"max\" or the name of a run");
  }
  return f;
}
} // namespace

G65File read_g65_case(const std::string& path, const std::vector<CaseOverride>& overrides) {
  return read_g65_impl(path, overrides, nullptr);
}

std::string resolved_g65_case_toml(const std::string& path) {
  auto resolved = std::make_shared<toml::table>();
  const G65File f = read_g65_impl(path, {}, resolved);
  // Written so that the text runs from any folder: the materials table by its absolute path,
  // the sweep as given (its arrays are read item by item, not as one value).
  resolved->insert_or_assign("materials",
                             std::filesystem::absolute(f.base.materials_file).string());
  const toml::table given = parse_toml_file(path);
  if (const toml::table* sweep = given["sweep"].as_table()) {
    for (const auto& [k, v] : *sweep)
      (*resolved)["sweep"].as_table()->insert_or_assign(k, v);
  } else {
    resolved->erase("sweep"); // only its default relative_to was recorded
  }
  std::ostringstream os;
  os << toml::toml_formatter{*resolved};
  return os.str() + "\n";
}

} // namespace msdm
