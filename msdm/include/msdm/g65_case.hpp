#pragma once
// Rubber-wheel (ASTM G65-like) abrasion cases (model.md section 3): the specimen, the sand
// grains, the wheel and its load, wear accounting, and an optional sweep. Two set-ups share
// the engine:
// - preset "physical" (default): SI units, Hertz line contact of the wheel, mass scaling;
// - preset "thesis": the thesis code's own set-up in its normalized units (model.md section 6),
//   with its slips left out;
// - preset "thesis_code": a replica of the thesis's program itself, slips included, each behind
//   a switch (thesis_code.hpp; it does not use the engine).

#include "msdm/input_error.hpp"
#include "msdm/lattice.hpp"
#include "msdm/material.hpp"
#include "msdm/thesis_code.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace msdm {

enum class WearCount : std::uint8_t {
  clusters,      // whatever is cut off from the fixed boundary (default)
  isolated_sites // the thesis code: only sites with every bond broken
};
// How the wheel drags a grain along (model.md section 3: "the wheel keeps dragging it").
enum class GrainDrive : std::uint8_t {
  velocity_reset, // the top row's horizontal velocity is reset to the wheel speed before each
                  // step and then integrated with the step's forces: a drag whose compliance
                  // (a row lags by F dt^2 / m per step) shrinks with the step (thesis preset)
  kinematic,      // the top row moves at exactly the wheel speed horizontally, whatever the
                  // step: the limit of velocity_reset as dt -> 0 (docs/g65.md, "The drag")
  friction,       // the rubber holds the top row at the wheel speed while the horizontal force
                  // that takes is at most drag_friction x the wheel's load on the grain, and
                  // slides on it with that force beyond (Coulomb stick-slip)
  friction_row,   // Coulomb friction as 'friction', but the rubber grips the top row as a
                  // whole: held, the row's centre of mass moves at the wheel speed and its
                  // sites move relative to one another as the grain's bonds make them (a
                  // grain can turn whole); 'friction' holds each site at the wheel speed.
                  // The physical preset's default (read_physical)
  guided,         // every site of the grain moves at exactly the wheel speed horizontally: the
                  // grain can neither shear nor tip, only be pressed. Not a model of the rubber:
                  // the moving counterpart of the static problem's guided grain, for the
                  // dynamic-versus-static check of the specimen (docs/g65.md)
};
const char* to_string(GrainDrive d);
// The physical preset's default wheel.entry_ramp_spacings (docs/decisions.md).
inline constexpr double kPhysicalEntryRampSpacings = 20.0;
// Every drive, in the order the reader lists them.
inline constexpr std::array kGrainDrives = {GrainDrive::velocity_reset, GrainDrive::kinematic,
                                            GrainDrive::friction, GrainDrive::friction_row,
                                            GrainDrive::guided};

enum class DepthLimit : std::uint8_t {
  surface,     // load only while the grain's top row is above the original surface (default): the
               // rubber cannot follow a grain into its own groove
  none,        // the wheel presses the grain wherever it is
  bands,       // the thesis code: load only while the grain's top is above a stepped depth
  worn_surface // as surface, but the surface is the worn one seen at the wheel's scale: the
               // mean height of the specimen's columns within the contact half-width of the
               // grain (the rubber conforms to a wear scar much wider than a grain, not to a
               // grain's own groove), so a long run keeps loading its grains (issue 14)
};
const char* to_string(DepthLimit d);

// The specimen's sides and bottom (docs/decisions.md, "Absorbing boundary"): fixed (the thesis),
// or fixed behind an absorbing layer of extra sites that carries waves away as the half-space
// the specimen is cut from would.
enum class SpecimenBoundary : std::uint8_t { fixed, absorbing };
const char* to_string(SpecimenBoundary b);

// The specimen's left and right sides (docs/decisions.md, "A window periodic along the sliding
// direction"): fixed (the thesis; with an absorbing boundary behind a layer) or periodic, its
// last column bonded to its first, so the window has no entry edge; the absorbing layer is then
// under it only. Each grain starts at its own seeded place along the period.
enum class SpecimenSides : std::uint8_t { fixed, periodic };
const char* to_string(SpecimenSides s);

// The case's set-up (see the top of this file); parsed once where the case is read.
enum class Preset : std::uint8_t { physical, thesis, thesis_code };
const char* to_string(Preset p);

struct G65Case {
  std::string file, title, materials_file;
  Preset preset = Preset::physical;
  ThesisCodeSwitches thesis_code; // preset "thesis_code": the replica's switches
  LatticeSpec lattice;
  int refine = 1;
  Material specimen, sand;
  int nx = 109, ny = 57; // specimen sites (after refinement)
  // specimen.nx = "contact" (physical preset): nx is sized to the wheel's contact at the run's
  // load when the case is finalised (contact_spanning_nx); the resolved nx is what a run uses.
  bool nx_spans_contact = false;
  // The members' defaults are the thesis-era numerics (fixed boundary, the `surface` depth limit;
  // LatticeSpec's own). A case file of the physical preset defaults to the final numerics
  // instead (read_physical in g65_case.cpp, docs/case-files.md).
  SpecimenBoundary boundary = SpecimenBoundary::fixed;
  SpecimenSides sides = SpecimenSides::fixed;
  int absorbing_layer_sites = 0; // extra sites beyond each side and the bottom (after refinement)
  int grain_n = 3;               // grain edge in sites (after refinement)
  int grains = 6;                // grains passing one after another
  // Composite specimen (model.md section 4): square particles of 'reinforcement' placed at
  // random in the matrix ('specimen'), fraction of the area, edge in sites (after refinement).
  Material reinforcement;
  double reinforcement_fraction = 0.0;
  int reinforcement_sites = 2;
  long microstructure_seed = -1; // -1: the run's seed

  // Wheel (physical preset).
  double wheel_radius_m = 0.1143;
  double wheel_width_m = 0.0127;
  double rubber_E_Pa = 6.6e6;
  double load_N = 100.0;
  double speed_m_s = 2.39;
  double load_sharing = 3000.0; // how many grain footprints of wheel pressure a grain carries
  // Thesis preset: relative load L; half-width round(29 sqrt(L)) sites, peak 1.2 sqrt(L)/5.
  double relative_load = 1.0;
  DepthLimit depth_limit = DepthLimit::surface;
  GrainDrive drive = GrainDrive::velocity_reset; // the thesis presets; physical: friction_row
  double drag_friction = 1.0; // rubber-on-grain friction coefficient of the friction drive
  // The wheel's load on a new grain rises smoothly (half cosine) over this much of the wheel's
  // travel, in spacings of lattice.spacing_m; 0: switched on at once (docs/g65.md, "Grain entry and
  // the time step"). The thesis presets: 0; the physical preset: kPhysicalEntryRampSpacings.
  double entry_ramp_spacings = 0.0;
  // Where along the path a grain starts: a seeded uniform offset in [0, this) spacings of
  // lattice.spacing_m (before refinement) past the specimen's first free column, a fresh one per
  // grain; the pass still ends at the fixed right column, so offset grains slide less. 0 (the
  // default): every grain starts within one spacing of the same place (docs/decisions.md,
  // "Where a grain starts").
  double entry_spread_spacings = 0.0;

  // Wear.
  WearCount wear_count = WearCount::clusters;
  bool remove_above_surface = false; // the thesis code deletes sites risen above the surface
  int wear_interval_steps = 100;     // connected components every this many steps

  // Time stepping.
  double dt_s = 0.0; // 0: dt_safety x the stable limit
  double dt_safety = 0.5;
  double dt_factor = 1.0; // multiplies the chosen dt (dt convergence studies)
  InputLocation dt_location;
  std::uint64_t seed = 1;
  std::size_t max_steps_per_pass = 10000000;

  // Outputs.
  int movie_pass = 0;        // the pass written as a .pvd time series (0: none)
  int frames_per_pass = 40;  // frames of that series
  long checkpoint_every = 0; // steps between checkpoints (0: none, except on interrupt)

  // The case file echoed as JSON (the sweep as written), shared: a sweep of 10^5 runs would
  // otherwise copy the whole file, sweep arrays included, into every run.
  std::shared_ptr<const std::string> toml_json;
};

// One run of a sweep: its name, the case with the swept values applied, and those values.
struct SweepRun {
  std::string name;
  G65Case c;
  std::vector<std::pair<std::string, std::string>> values; // key -> value as text
};

struct G65File {
  G65Case base;
  bool has_sweep = false;
  std::vector<std::string> sweep_keys;
  std::vector<SweepRun> runs;      // one run (the base case) when there is no sweep
  std::string relative_to = "max"; // relative losses: "max" of the sweep or a run name
};

// Every input of a resolved case that shapes its run, as text in one canonical form (numbers in
// hexadecimal floating point, materials with all their properties): the checkpoint fingerprint
// hashes it. The outputs (movie, checkpoint interval), the echo and the file names are left out.
// A new field of G65Case, Material or LatticeSpec must be added here: a size check in
// g65_case.cpp fails the build until it is.
std::string canonical_case_text(const G65Case& c);

// The seed of the specimen's microstructure.
std::uint64_t microstructure_seed(const G65Case& c);

// A value set over a case file's own before it is read: a dotted key ("thesis_code.Q1",
// "lattice.stencil", "sweep.relative_load") and the value as TOML text ("\"global\"", "[0.5, 2]").
// The validation ladder changes one thing per rung this way; the run's echoed inputs show it.
struct CaseOverride {
  std::string key, value_toml;
};

// The keys a [sweep] table may take, in the order the reader knows them.
std::vector<std::string> g65_sweep_key_names();

// Reads and validates a g65 case file (problem = "g65"), expanding its sweep.
G65File read_g65_case(const std::string& path, const std::vector<CaseOverride>& overrides = {});

// The case as TOML with every value the reader used, given or default (msdm check --dump): the
// materials table by its absolute path, the sweep as given. read_g65_case of the text resolves
// to the same runs (the same canonical_case_text).
std::string resolved_g65_case_toml(const std::string& path);

} // namespace msdm
