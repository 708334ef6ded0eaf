// Rubber-wheel abrasion: the Hertz loader against its closed form, the entry ramp of a grain's
// load, wear by connected components on hand-made damage, checkpoints (resume bit-identical,
// damaged or foreign files refused), determinism for any thread count, and the g65 case
// reader's errors.

#include "msdm/abrasion.hpp"
#include "msdm/absorbing_layer.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm/parallel.hpp"
#include "msdm/wear.hpp"
#include "msdm/wheel.hpp"
#include "msdm/wheel_load.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>

namespace msdm {
namespace {

namespace fs = std::filesystem;

// A small physical case: 24 x 12 specimen, two 3 x 3 grains, a high load so that it wears.
// The velocity-reset drag unless 'wheel' names a drive, and the load at once unless it names a
// ramp: the tests' recorded behaviour predates the physical defaults' friction drag and entry
// ramp.
const std::string kResetDrive = "drive = \"velocity_reset\"\n";
const std::string kLoadAtOnce = "entry_ramp_spacings = 0.0\n";
std::string small_case(const std::string& extra = "", const std::string& wheel = "") {
  const bool names_drive = wheel.find("drive =") != std::string::npos;
  const bool names_ramp = wheel.find("entry_ramp_spacings =") != std::string::npos;
  return std::string("problem = \"g65\"\nmaterials = \"") + MSDM_SOURCE_DIR +
         "/cases/materials.toml\"\n"
         "[lattice]\nstencil = \"moore\"\nplane = \"strain\"\nspacing_m = 100e-6\n"
         "[specimen]\nmaterial = \"Al6061\"\nnx = 24\nny = 12\n"
         "[sand]\ngrains = 2\n"
         "[wheel]\nload_N = 130.0\nspeed_m_s = 2.39\n" +
         (names_drive ? std::string() : kResetDrive) + (names_ramp ? std::string() : kLoadAtOnce) +
         wheel + extra;
}

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("msdm_abrasion_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

G65Case load(const std::string& name, const std::string& text) {
  return read_g65_case(write_case(name, text).string()).runs.front().c;
}

// [lattice] refine divides the spacing once: four times the sites on the same specimen in
// metres, the stable step halved (it scales with the spacing at a fixed thickness). The same
// through a swept refine.
TEST(G65Case, RefineHalvesTheSpacingOnceForTheSameSpecimen) {
  const std::string plain = small_case();
  std::string refined = plain;
  refined.replace(refined.find("spacing_m = 100e-6\n"), 19,
                  "spacing_m = 100e-6\nthickness_m = 100e-6\nrefine = 2\n");
  std::string fixed_t = plain;
  fixed_t.replace(fixed_t.find("spacing_m = 100e-6\n"), 19,
                  "spacing_m = 100e-6\nthickness_m = 100e-6\n");
  const G65Case a = load("refine1", fixed_t), b = load("refine2", refined);
  EXPECT_DOUBLE_EQ(b.lattice.l0_m, a.lattice.l0_m / 2);
  EXPECT_EQ(b.nx, 2 * a.nx);
  EXPECT_EQ(b.ny, 2 * a.ny);
  EXPECT_EQ(b.grain_n, 2 * a.grain_n);
  const AbrasionSim sa(a), sb(b);
  EXPECT_NEAR(sb.specimen_width_m(), sa.specimen_width_m(), 0.06 * sa.specimen_width_m());
  EXPECT_NEAR(sb.dt_s() / sa.dt_s(), 0.5, 1e-9);
  // A swept refine gives the same case as [lattice] refine.
  const G65Case c =
      read_g65_case(write_case("refine_sweep", fixed_t + "[sweep]\nrefine = [2]\n").string())
          .runs.front()
          .c;
  EXPECT_DOUBLE_EQ(c.lattice.l0_m, b.lattice.l0_m);
  EXPECT_EQ(c.nx, b.nx);
}

// The checkpoint fingerprint covers the whole resolved case: any input that shapes the run
// changes it (a checkpoint of the edited case would otherwise resume).
TEST(Checkpoint, FingerprintCoversMicrostructureAndEveryMaterialProperty) {
  const std::string table_path = std::string(MSDM_SOURCE_DIR) + "/cases/materials.toml";
  auto fp = [&](const std::string& name, const std::string& spec_extra,
                const std::string& table = "") {
    std::string text = small_case();
    text.replace(text.find("ny = 12\n"), 8, "ny = 12\n" + spec_extra);
    if (!table.empty()) { // the same case on an edited materials table
      const fs::path mp = fs::temp_directory_path() / ("msdm_fp_" + name + "_materials.toml");
      std::ofstream(mp) << table;
      text.replace(text.find(table_path), table_path.size(), mp.string());
    }
    return AbrasionSim(load("fp_" + name, text)).fingerprint();
  };
  const std::string sic = "reinforcement = \"SiC\"\nreinforcement_fraction = 0.1\n";
  const std::uint64_t base = fp("base", sic);
  EXPECT_EQ(base, fp("base_again", sic));
  EXPECT_NE(base, fp("fraction", "reinforcement = \"SiC\"\nreinforcement_fraction = 0.2\n"));
  EXPECT_NE(base, fp("sites", sic + "reinforcement_sites = 3\n"));
  EXPECT_NE(base, fp("seed", sic + "microstructure_seed = 7\n"));
  EXPECT_NE(base, fp("interface", sic + "interface_strength_Pa = 2e8\n"));
  EXPECT_NE(base, fp("plain", ""));
  // A property other than E of the specimen's material, edited in the materials table.
  std::ifstream in(table_path);
  std::string table((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string same = table;
  table.replace(table.find("sigma_y_Pa = 300e6"), 18, "sigma_y_Pa = 310e6");
  EXPECT_EQ(base, fp("table_same", sic, same));
  EXPECT_NE(base, fp("sigma_y", sic, table));
}

// Run folders: one path component each, and never shared by two runs of a sweep.
TEST(G65Case, SweepRunNamesAreUniqueSinglePathComponents) {
  auto refused = [&](const std::string& name, const std::string& sweep) {
    try {
      load(name, small_case() + "[sweep]\n" + sweep);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("share the folder"), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << sweep;
  };
  refused("dup_equal", "load_N = [50, 50]\n");
  refused("dup_alike", "load_N = [50.0000001, 50.0000002]\n");
  // A hostile material name cannot leave the sweep folder.
  const fs::path table = fs::temp_directory_path() / "msdm_hostile_materials.toml";
  {
    std::ifstream in(std::string(MSDM_SOURCE_DIR) + "/cases/materials.toml");
    std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    t += "\n[\"x/../../../../ESCAPED\"]\nE_Pa = 66e9\nsigma_y_Pa = 300e6\nsigma_T_Pa = 349e6\n"
         "eps_f = 0.15\nrho_kg_m3 = 2700.0\n";
    std::ofstream(table) << t;
  }
  std::string text = small_case() + "[sweep]\nmaterial = [\"x/../../../../ESCAPED\", \"Al6061\"]\n";
  const std::string src = std::string(MSDM_SOURCE_DIR) + "/cases/materials.toml";
  text.replace(text.find(src), src.size(), table.string());
  const G65File f = read_g65_case(write_case("hostile", text).string());
  for (const SweepRun& r : f.runs) {
    EXPECT_EQ(fs::path(r.name).filename().string(), r.name);
    EXPECT_EQ(r.name.find('/'), std::string::npos);
  }
}

TEST(Hertz, HalfWidthPeakAndTotalForce) {
  const double N = 130.0, w = 0.0127, R = 0.1143, E = 6.6e6;
  const HertzLineContact h = hertz_line_contact(N, w, R, E);
  const double pi = std::acos(-1.0), F = N / w;
  EXPECT_NEAR(h.half_width_m, std::sqrt(4 * R * F / (pi * E)), 1e-15);
  EXPECT_NEAR(h.p_max_Pa, 2 * F / (pi * h.half_width_m), 1e-9);
  // The thesis's largest load gives 2a = 3.0 cm with this rubber modulus (model.md section 3).
  EXPECT_NEAR(2 * h.half_width_m, 0.030, 0.0005);
  // The elliptical pressure carries the line load: integral of P over [-a, a] = F.
  const int n = 200000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double x = -h.half_width_m + (k + 0.5) * 2 * h.half_width_m / n;
    sum += h.pressure_Pa(x) * 2 * h.half_width_m / n;
  }
  EXPECT_NEAR(sum / F, 1.0, 1e-6);
  EXPECT_EQ(h.pressure_Pa(1.01 * h.half_width_m), 0.0);
}

TEST(Wear, ConnectedComponentsAndIsolatedSites) {
  const G65Case c = load("components", small_case());
  Lattice lat = build_g65_lattice(c);
  const Body& b = lat.bodies[AbrasionSim::kSpecimen];
  EXPECT_TRUE(detached_from_anchors(lat, 0).empty());
  // Cut a 2 x 2 block at the surface loose: break every bond from it to the rest.
  auto in_block = [&](std::size_t s) {
    const int i = int((s - b.first_site) % b.nx), j = int((s - b.first_site) / b.nx);
    return i >= 10 && i <= 11 && j >= b.ny - 2;
  };
  const int ndir = lat.ndir();
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i) {
      const std::size_t p = b.site(i, j);
      for (int d = 0; d < ndir; ++d) {
        const std::int32_t q = lat.neighbour[p * ndir + d];
        if (q != kNoSite && in_block(p) != in_block(std::size_t(q)))
          lat.bond_flags[lat.bond_index(p, d)] |= kBondBroken;
      }
    }
  const std::vector<std::size_t> worn = detached_from_anchors(lat, 0);
  EXPECT_EQ(worn.size(), 4u);
  EXPECT_TRUE(isolated_sites(lat, 0).empty()); // the thesis count misses a cluster
  // Break the block's inner bonds too: now four isolated sites.
  for (std::size_t p : worn)
    for (int d = 0; d < ndir; ++d)
      if (lat.neighbour[p * ndir + d] != kNoSite)
        lat.bond_flags[lat.bond_index(p, d)] |= kBondBroken;
  EXPECT_EQ(isolated_sites(lat, 0).size(), 4u);
  remove_sites(lat, worn);
  EXPECT_TRUE(detached_from_anchors(lat, 0).empty());
  for (std::size_t p : worn)
    EXPECT_FALSE(lat.active[p]);
}

// The worn surface at the wheel's scale: uniform wear of two rows lowers it two spacings; a
// grain-wide groove four rows deep lowers it by 4 x 3 / (columns in the window) spacings only.
TEST(Wear, WornSurfaceFollowsTheScarNotAGroove) {
  // The fixed boundary: the columns below are the specimen's own, with no layer beside them.
  std::string text = small_case();
  text.replace(text.find("ny = 12\n"), 8, "ny = 12\nboundary = \"fixed\"\n");
  const G65Case c = load("worn_surface", text);
  Lattice lat = build_g65_lattice(c);
  const Body& b = lat.bodies[AbrasionSim::kSpecimen];
  const double l0 = c.lattice.l0_m, top = (c.ny - 1) * l0;
  const double wide = 1.0; // m: every column
  EXPECT_DOUBLE_EQ(worn_surface_y(lat, 0, 0, b.nx - 1, 0.0, wide), top);
  std::vector<std::size_t> groove;
  for (int j = b.ny - 4; j < b.ny; ++j)
    for (int i = 10; i < 13; ++i)
      groove.push_back(b.site(i, j));
  remove_sites(lat, groove);
  EXPECT_NEAR(worn_surface_y(lat, 0, 0, b.nx - 1, 0.0, wide), top - 4.0 * 3.0 / b.nx * l0, 1e-15);
  // A window one column wide at the groove sees its bottom.
  const double x_groove = (11 + b.i0) * l0;
  EXPECT_NEAR(worn_surface_y(lat, 0, 0, b.nx - 1, x_groove, 0.1 * l0), top - 4.0 * l0, 1e-15);
  std::vector<std::size_t> rows;
  for (int j = b.ny - 2; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i)
      if (lat.active[b.site(i, j)])
        rows.push_back(b.site(i, j));
  remove_sites(lat, rows);
  EXPECT_NEAR(worn_surface_y(lat, 0, 0, b.nx - 1, 0.0, wide),
              top - 2.0 * l0 - 2.0 * 3.0 / b.nx * l0, 1e-15);
}

// A physical-preset case that names none of them gets the numerics issue 14's studies chose:
// mass scale 250, node-based surfaces, the absorbing layer, the load reference on the worn
// surface, the rubber's friction gripping the top row as a whole with mu = 1 and the load raised
// over the first 20 spacings; the thesis preset keeps the thesis's set-up. (Fails if a default
// reverts.)
TEST(G65Case, PhysicalPresetDefaultsAreTheFinalNumerics) {
  std::string text = small_case();
  text.erase(text.find(kResetDrive), kResetDrive.size());
  text.erase(text.find(kLoadAtOnce), kLoadAtOnce.size());
  const G65Case c = load("defaults", text);
  EXPECT_EQ(c.preset, Preset::physical);
  EXPECT_EQ(c.drive, GrainDrive::friction_row);
  EXPECT_EQ(c.drag_friction, 1.0);
  EXPECT_EQ(c.entry_ramp_spacings, 20.0);
  EXPECT_EQ(c.lattice.mass_scale, 250.0);
  EXPECT_EQ(c.lattice.surface, SurfaceRule::node_based);
  EXPECT_EQ(c.boundary, SpecimenBoundary::absorbing);
  EXPECT_EQ(c.absorbing_layer_sites, AbsorbingLayerShape{}.sites);
  EXPECT_EQ(c.depth_limit, DepthLimit::worn_surface);
  const G65Case t = load("thesis_defaults", std::string("problem = \"g65\"\npreset = \"thesis\"\n"
                                                        "materials = \"") +
                                                MSDM_SOURCE_DIR +
                                                "/cases/materials.toml\"\n"
                                                "[specimen]\nmaterial = \"HR_steel\"\n");
  EXPECT_EQ(t.lattice.mass_scale, 1.0);
  EXPECT_EQ(t.lattice.surface, SurfaceRule::uniform);
  EXPECT_EQ(t.boundary, SpecimenBoundary::fixed);
  EXPECT_EQ(t.depth_limit, DepthLimit::bands);
  EXPECT_EQ(t.drive, GrainDrive::velocity_reset);
  EXPECT_EQ(t.entry_ramp_spacings, 0.0);
}

// specimen.nx = "contact": the specimen spans the wheel's contact at each run's load, so a grain's
// centre (its entry jitter of up to one spacing included) starts and ends the pass where the
// Hertz load is zero, and two sites fewer would start it inside the contact.
TEST(G65Case, ContactWideSpecimenLoadsTheGrainFromZero) {
  std::string text = small_case("[sweep]\nload_N = [50.0, 100.0, 150.0]\n");
  text.replace(text.find("nx = 24\n"), 8, "nx = \"contact\"\n");
  const G65File f = read_g65_case(write_case("contact_wide", text).string());
  ASSERT_EQ(f.runs.size(), 3u);
  int previous_nx = 0;
  for (const auto& run : f.runs) {
    const G65Case& c = run.c;
    const HertzLineContact h = wheel_contact(c);
    const double l0 = c.lattice.l0_m;
    EXPECT_EQ(c.nx % 2, 1);
    EXPECT_GT(c.nx, previous_nx) << "a higher load, a wider contact";
    previous_nx = c.nx;
    // The grain's first column over specimen column 1, its centre (grain_n - 1) / 2 further on.
    auto start_centre_m = [&](int nx, double jitter) {
      return (-0.5 * (nx - 1) + 1.0 + 0.5 * (c.grain_n - 1) + jitter) * l0;
    };
    EXPECT_EQ(grain_load_N(c, h, start_centre_m(c.nx, 1.0)), 0.0) << c.load_N << " N";
    EXPECT_EQ(grain_load_N(c, h, -start_centre_m(c.nx, 1.0)), 0.0) << c.load_N << " N";
    EXPECT_GT(grain_load_N(c, h, start_centre_m(c.nx - 2, 1.0)), 0.0) << c.load_N << " N";
  }
}

// An absorbing boundary adds the layer around the specimen and leaves the specimen where it was:
// same surface height, same columns under the grain, damping only in the layer, growing
// outwards.
TEST(G65Case, AbsorbingLayerSurroundsTheSpecimen) {
  std::string text = small_case();
  text.replace(text.find("ny = 12\n"), 8, "ny = 12\nboundary = \"fixed\"\n");
  const G65Case fixed = load("fixed_bc", text);
  ASSERT_EQ(fixed.boundary, SpecimenBoundary::fixed);
  text.replace(text.find("boundary = \"fixed\""), 18, "boundary = \"absorbing\"");
  const G65Case absorbing = load("absorbing_bc", text);
  ASSERT_EQ(absorbing.boundary, SpecimenBoundary::absorbing);
  const int L = absorbing.absorbing_layer_sites;
  EXPECT_EQ(L, 16);
  const Lattice a = build_g65_lattice(fixed), b = build_g65_lattice(absorbing);
  const Body &sa = a.bodies[0], &sb = b.bodies[0];
  EXPECT_EQ(sb.nx, sa.nx + 2 * L);
  EXPECT_EQ(sb.ny, sa.ny + L);
  for (int j = 0; j < sa.ny; ++j)
    for (int i = 0; i < sa.nx; ++i) {
      EXPECT_EQ(a.X[sa.site(i, j)], b.X[sb.site(i + L, j + L)]);
      EXPECT_EQ(a.Y[sa.site(i, j)], b.Y[sb.site(i + L, j + L)]);
      EXPECT_EQ(b.damping_1_s[sb.site(i + L, j + L)], 0.0);
    }
  EXPECT_TRUE(a.damping_1_s.empty());
  // Rates grow towards the fixed edges, along the bottom and the sides alike.
  const int mid = sb.nx / 2;
  for (int j = 1; j < L; ++j)
    EXPECT_GT(b.damping_1_s[sb.site(mid, j - 1)], b.damping_1_s[sb.site(mid, j)]);
  EXPECT_EQ(b.damping_1_s[sb.site(mid, 0)], b.damping_1_s[sb.site(0, sb.ny - 1)]);
  // The grains start over the same column.
  EXPECT_EQ(a.X[a.bodies[1].first_site], b.X[b.bodies[1].first_site]);
  EXPECT_NE(AbrasionSim(fixed).fingerprint(), AbrasionSim(absorbing).fingerprint());
}

struct Snapshot {
  std::vector<double> x, y, vx, vy, rest;
  std::size_t worn = 0;
  double damage = 0;
};
Snapshot snapshot(const AbrasionSim& sim) {
  const Lattice& l = sim.lattice();
  return {
      l.x, l.y, l.vx, l.vy, l.rest_m, sim.totals().worn_sites, sim.totals().mean_sand_damage_pct};
}
void expect_same(const Snapshot& a, const Snapshot& b) {
  EXPECT_TRUE(a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.rest == b.rest)
      << "states differ";
  EXPECT_EQ(a.worn, b.worn);
  EXPECT_EQ(a.damage, b.damage);
}

TEST(Abrasion, WearsAndReportsDiagnostics) {
  AbrasionSim sim(load("wears", small_case()));
  ASSERT_TRUE(sim.run({}));
  ASSERT_EQ(sim.passes().size(), 2u);
  const AbrasionTotals t = sim.totals();
  EXPECT_GT(t.worn_sites, 0u) << "130 N on Al 6061 must wear";
  EXPECT_GT(t.steps, 0u);
  EXPECT_EQ(t.steps, 2 * sim.steps_per_pass_estimate());
  EXPECT_GT(t.ke_ie_ratio, 0.0);
  EXPECT_NEAR(t.volume_loss_mm3, double(t.worn_sites) * 1e-3, 1e-12); // (100 um)^3 per site
}

// One grain body serves every pass: the lattice does not grow with the grains, and each pass
// starts with a whole, unstrained grain even after the last one was crushed (a grain whose
// bonds were not restored would start this pass broken, and the test fails).
TEST(Abrasion, EveryPassMeetsAFreshGrainFromOneBody) {
  G65Case c = load("fresh_grain", small_case()); // the load at once: pass 1 crushes its grain
  G65Case many = c;
  many.grains = 300;
  const Lattice fresh = build_g65_lattice(c);
  EXPECT_EQ(fresh.bodies.size(), 2u);
  EXPECT_EQ(build_g65_lattice(many).size(), fresh.size());
  const Body& g = fresh.bodies[AbrasionSim::kGrain];

  c.movie_pass = 2;
  AbrasionSim sim(c);
  std::atomic<bool> stop{false};
  AbrasionCallbacks cb;
  cb.stop = &stop;
  int checked = 0;
  cb.frame = [&](int pass, std::size_t step, double) {
    if (pass != 2 || step != 0)
      return;
    const Lattice& lat = sim.lattice();
    for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s) {
      EXPECT_EQ(lat.active[s], 1) << "site " << s;
      EXPECT_EQ(lat.y[s], lat.Y[s]);
      for (int slot = 0; slot < lat.nown(); ++slot) {
        const std::size_t bi = lat.bond(s, slot);
        EXPECT_EQ(lat.bond_flags[bi], fresh.bond_flags[bi]) << "site " << s << " slot " << slot;
        EXPECT_EQ(lat.rest_m[bi], fresh.rest_m[bi]);
        EXPECT_EQ(lat.alpha_m[bi], fresh.alpha_m[bi]);
      }
    }
    ++checked;
    stop = true;
  };
  EXPECT_FALSE(sim.run(cb));
  EXPECT_EQ(checked, 1);
  ASSERT_GE(sim.passes().size(), 1u);
  EXPECT_GT(sim.passes()[0].sand_lost_sites, 0u) << "pass 1 must break its grain for the check";
}

// Runs are not bounded by a per-grain body any more: 300 passes on a tiny, fast specimen.
TEST(Abrasion, RunsPastTwoHundredAndFiftyFourGrains) {
  std::string text = small_case();
  text.replace(text.find("nx = 24\nny = 12\n"), 16, "nx = 12\nny = 6\n");
  text.replace(text.find("grains = 2"), 10, "grains = 300");
  text.replace(text.find("spacing_m = 100e-6\n"), 19, "spacing_m = 100e-6\nmass_scale = 16000\n");
  AbrasionSim sim(load("many_grains", text));
  ASSERT_TRUE(sim.run({}));
  EXPECT_EQ(sim.passes().size(), 300u);
  EXPECT_EQ(sim.current_pass(), 300);
  EXPECT_EQ(sim.lattice().bodies.size(), 2u);
}

// The entry ramp's share of the load: a half cosine from 0 to 1 over the ramp, flat (zero
// slope) at both ends, 1 beyond the ramp and without one.
TEST(Hertz, EntryRampIsASmoothHalfCosine) {
  const double ramp = 2e-3;
  EXPECT_EQ(entry_ramp_factor(0.0, ramp), 0.0);
  EXPECT_NEAR(entry_ramp_factor(0.5 * ramp, ramp), 0.5, 1e-15);
  EXPECT_NEAR(entry_ramp_factor(0.25 * ramp, ramp), 0.5 * (1.0 - std::sqrt(0.5)), 1e-15);
  EXPECT_EQ(entry_ramp_factor(ramp, ramp), 1.0);
  EXPECT_EQ(entry_ramp_factor(3.0 * ramp, ramp), 1.0);
  EXPECT_EQ(entry_ramp_factor(0.0, 0.0), 1.0); // no ramp: the load at once
  const double h = 1e-6 * ramp;
  EXPECT_LT(entry_ramp_factor(h, ramp) / h, 1e-3 / ramp);                // slope 0 at the start
  EXPECT_LT((1.0 - entry_ramp_factor(ramp - h, ramp)) / h, 1e-3 / ramp); // and at the end
  for (int k = 1; k < 100; ++k)
    EXPECT_GT(entry_ramp_factor(k * ramp / 100, ramp),
              entry_ramp_factor((k - 1) * ramp / 100, ramp));
}

// The wheel's force on a grain follows the entry ramp: over the first ramp_spacings of the
// wheel's travel it is the Hertz load at the grain's position times the half cosine, then the
// Hertz load; without a ramp the Hertz load from the first step.
void expect_ramped_load(const std::string& name, double ramp_spacings) {
  G65Case c = load(name, small_case());
  c.grains = 1;
  c.entry_ramp_spacings = ramp_spacings;
  c.checkpoint_every = 1; // the callback below sees every step
  AbrasionSim sim(c);
  const Body& g = sim.lattice().bodies[1];
  const double ramp_m = ramp_spacings * c.lattice.l0_m;
  std::size_t checked = 0;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    const std::size_t k = sim.total_steps() - 1; // the step the force was applied in
    const double travel = double(k) * sim.dt_s() * c.speed_m_s;
    if (travel > 2.0 * ramp_m + 5.0 * c.lattice.l0_m)
      return;
    for (std::size_t p = g.first_site; p < g.first_site + g.size(); ++p)
      if (!sim.lattice().active[p])
        return; // a broken grain carries its share on what is left of its top row
    double xc = 0.0;
    for (int i = 0; i < g.nx; ++i)
      xc += sim.lattice().x[g.site(i, g.ny - 1)] / g.nx;
    // The grain moved one step since the force was applied: 1e-5 of the Hertz load's scale.
    EXPECT_NEAR(sim.wheel_force_N(), sim.grain_load_N(xc) * entry_ramp_factor(travel, ramp_m),
                1e-4 * sim.grain_load_N(0.0))
        << "step " << k;
    ++checked;
  };
  EXPECT_TRUE(sim.run(cb));
  EXPECT_GT(checked, 1000u); // until the grain breaks: two thirds of the 5-spacing ramp
}

TEST(Abrasion, WheelForceFollowsTheEntryRamp) {
  expect_ramped_load("ramp_none", 0.0);
  expect_ramped_load("ramp_5", 5.0);
  // The ramp shapes the run, so it is in the checkpoint's fingerprint; no ramp leaves the case's
  // text as it was before the option existed (checkpoints of such runs still resume).
  G65Case c = load("ramp_fp", small_case());
  const std::string plain = canonical_case_text(c);
  EXPECT_EQ(plain.find("entry_ramp"), std::string::npos);
  const std::uint64_t none = AbrasionSim(c).fingerprint();
  c.entry_ramp_spacings = 5.0;
  EXPECT_NE(AbrasionSim(c).fingerprint(), none);
  EXPECT_NE(canonical_case_text(c).find("entry_ramp"), std::string::npos);
}

// wheel.entry_spread_spacings: grain k starts a seeded uniform offset in [0, S) spacings past
// where it starts without the spread (the one-spacing jitter stays as it was), and its pass
// still ends when the wheel has carried its leading column to the fixed right column, so its
// pass is that much shorter. Without the spread every offset is 0 and every pass the same.
TEST(Abrasion, EntrySpreadStartsEachGrainAtItsOwnOffsetAndEndsItAtTheSameColumn) {
  G65Case c = load("spread", small_case("", "drive = \"guided\"\n")); // stays whole
  c.grains = 6;
  c.checkpoint_every = 1; // the callback below sees every step
  const AbrasionSim plain(c);
  for (int k = 0; k < c.grains; ++k) {
    EXPECT_EQ(plain.entry_offset_m(k), 0.0);
    EXPECT_EQ(plain.pass_steps(k), plain.steps_per_pass_estimate());
  }
  const G65Case without = c;
  c.entry_spread_spacings = 12.0;
  AbrasionSim sim(c);
  const double l0 = c.lattice.l0_m, V = c.speed_m_s, dt = sim.dt_s();
  const double path_m = (c.nx - 2.0 - c.grain_n) * l0;
  std::vector<double> start_shift(std::size_t(c.grains), -1.0);
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    const int k = sim.current_pass();
    if (k >= c.grains || start_shift[std::size_t(k)] >= 0.0)
      return;
    const Body& g = sim.lattice().bodies[AbrasionSim::kGrain];
    const std::size_t s = g.site(0, 0);
    if (sim.lattice().active[s]) // the first step of pass k: the grain moved V dt, guided
      start_shift[std::size_t(k)] = sim.lattice().x[s] - sim.lattice().X[s] - V * dt;
  };
  ASSERT_TRUE(sim.run(cb));
  const AbrasionSim reference(without);
  double smallest = 1e9, largest = 0.0;
  for (int k = 0; k < c.grains; ++k) {
    const double off = sim.entry_offset_m(k);
    smallest = std::min(smallest, off);
    largest = std::max(largest, off);
    EXPECT_GE(off, 0.0);
    EXPECT_LT(off, 12.0 * l0);
    // Where it started: the offset past the unspread start, whose jitter is under one spacing.
    EXPECT_GE(start_shift[std::size_t(k)] - off, -1e-9 * l0) << "grain " << k;
    EXPECT_LT(start_shift[std::size_t(k)] - off, l0) << "grain " << k;
    // Where it ended: the same column for every grain, within one step of the wheel's travel.
    const std::size_t n = sim.passes()[std::size_t(k)].steps;
    EXPECT_EQ(n, sim.pass_steps(k));
    EXPECT_GE(double(n) * V * dt, path_m - off - 1e-9 * l0);
    EXPECT_LT(double(n) * V * dt, path_m - off + V * dt);
    EXPECT_EQ(sim.passes()[std::size_t(k)].sand_lost_sites, 0u);
  }
  EXPECT_GT(largest - smallest, 3.0 * l0); // the grains did not start together
  // The offsets are uniform over [0, S): 254 of them.
  double mean = 0.0, lo = 1e9, hi = 0.0;
  for (int k = 0; k < 254; ++k) {
    const double u = sim.entry_offset_m(k) / (12.0 * l0);
    mean += u / 254.0;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(mean, 0.5, 4.0 / std::sqrt(12.0 * 254.0));
  EXPECT_LT(lo, 0.02);
  EXPECT_GT(hi, 0.98);
  // The spread shapes the run, so it is in the fingerprint; none leaves the case's text as it was.
  EXPECT_EQ(canonical_case_text(without).find("entry_spread"), std::string::npos);
  EXPECT_NE(canonical_case_text(c).find("entry_spread"), std::string::npos);
  EXPECT_NE(sim.fingerprint(), reference.fingerprint());
}

// The spread and the ramp are given in spacings of lattice.spacing_m: refined, a grain's offset
// and its ramp are the same distance. And it must leave the last grain a path (below nx - 3 -
// grain_sites).
TEST(G65Case, EntrySpreadAndRampAreDistancesAndTheSpreadLeavesAPath) {
  const std::string text = small_case("", "entry_spread_spacings = 10.0\n");
  std::string refined = text;
  refined.replace(refined.find("spacing_m = 100e-6\n"), 19, "spacing_m = 100e-6\nrefine = 2\n");
  G65Case a = load("spread1", text), b = load("spread2", refined);
  EXPECT_EQ(a.entry_spread_spacings, 10.0);
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(AbrasionSim(b).entry_offset_m(k), AbrasionSim(a).entry_offset_m(k), 1e-15);
  // So is the entry ramp (it was in spacings of the refined lattice before 2026-12-24).
  a.entry_ramp_spacings = b.entry_ramp_spacings = 20.0;
  EXPECT_DOUBLE_EQ(AbrasionSim(a).entry_ramp_m(), 20.0 * 100e-6);
  EXPECT_DOUBLE_EQ(AbrasionSim(b).entry_ramp_m(), 20.0 * 100e-6);
  // nx 24, grain 3: at most 18 spacings (a value of 18 would leave the last grain no path).
  EXPECT_NO_THROW(load("spread_ok", small_case("", "entry_spread_spacings = 17.5\n")));
  try {
    load("spread_far", small_case("", "entry_spread_spacings = 18.0\n"));
    ADD_FAILURE() << "a spread of the whole path was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wheel.entry_spread_spacings"), std::string::npos) << what;
    EXPECT_NE(what.find("18"), std::string::npos) << what;
    EXPECT_NE(what.find("below nx - 3 - grain_sites = 18"), std::string::npos) << what;
  }
}

// What the ramp is for: a grain loaded at once under the calibrated load (Al 6061, 130 N) is
// crushed on entry by its own overshoot; raised over 20 spacings, the same load leaves it whole
// (docs/g65.md, "Grain entry and the time step": on the thesis-size specimen 89 % against 0 %
// sand damage).
TEST(Abrasion, GrainLoadedAtOnceIsCrushedLoadedSmoothlySurvives) {
  G65Case c = load("crush_step", small_case());
  c.grains = 1;
  AbrasionSim step(c);
  ASSERT_TRUE(step.run({}));
  c.entry_ramp_spacings = 20.0;
  AbrasionSim ramp(c);
  ASSERT_TRUE(ramp.run({}));
  std::printf("sand damage: load at once %.1f %%, 20-spacing ramp %.1f %%\n",
              step.totals().mean_sand_damage_pct, ramp.totals().mean_sand_damage_pct);
  EXPECT_GT(step.totals().mean_sand_damage_pct, 50.0);
  EXPECT_EQ(ramp.totals().mean_sand_damage_pct, 0.0);
  // The pass record says when the grain first broke: early in the pass loaded at once, never
  // under the ramp. (Whole is not upright: under this drag the ramped grain turns over, a lean
  // of two spacings, docs/g65.md.)
  const PassResult& crushed = step.passes().front();
  const PassResult& whole = ramp.passes().front();
  std::printf("first break after %.3g spacings, largest lean %.3g / %.3g spacings\n",
              crushed.sand_first_break_spacings, crushed.grain_max_lean_spacings,
              whole.grain_max_lean_spacings);
  EXPECT_GT(crushed.sand_first_break_spacings, 0.0);
  EXPECT_LT(crushed.sand_first_break_spacings, 5.0);
  EXPECT_TRUE(std::isnan(whole.sand_first_break_spacings));
}

// The wheel's drag on the grain's top row (docs/g65.md, "The drag"). velocity_reset: each step
// starts the row at the wheel speed and integrates the step's force, so a site advances by
// (V + fx dt / m) dt and a row pushed back by the specimen lags the wheel by fx dt^2 / m per
// step, a compliance that vanishes only as dt -> 0. kinematic: the row advances by exactly V dt
// whatever the force. Checked at every step of a pass while the grain's top row is whole.
double drag_lag_m(const std::string& name, GrainDrive drive, std::size_t& checked) {
  // Raised over 20 spacings the load leaves the grain whole for the pass (the test below).
  G65Case c = load(name, small_case("", std::string("entry_ramp_spacings = 20.0\ndrive = \"") +
                                            to_string(drive) + "\"\n"));
  c.grains = 1;
  EXPECT_EQ(c.drive, drive);
  c.checkpoint_every = 1; // the callback below sees every step
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  const Body& g = lat.bodies[1];
  const std::size_t s = g.site(1, g.ny - 1); // the middle of the top row
  const double V = c.speed_m_s, dt = sim.dt_s();
  double x_before = 0.0, fx_before = 0.0, lag = 0.0;
  bool have_before = false;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    bool whole = true;
    for (int i = 0; i < g.nx; ++i)
      whole = whole && lat.active[g.site(i, g.ny - 1)];
    if (have_before && whole && sim.current_pass() == 0) {
      const double pushed = drive == GrainDrive::kinematic ? 0.0 : fx_before * dt / lat.mass[s];
      EXPECT_NEAR(lat.x[s] - x_before, (V + pushed) * dt, 1e-15) << "step " << sim.total_steps();
      lag += V * dt - (lat.x[s] - x_before);
      ++checked;
    }
    have_before = whole && sim.current_pass() == 0;
    x_before = lat.x[s];
    fx_before = lat.fx[s];
  };
  EXPECT_TRUE(sim.run(cb));
  return lag;
}

TEST(Abrasion, KinematicDragMovesTheTopRowAtExactlyTheWheelSpeed) {
  std::size_t reset_steps = 0, kinematic_steps = 0;
  const double reset_lag = drag_lag_m("drag_reset", GrainDrive::velocity_reset, reset_steps);
  const double kinematic_lag = drag_lag_m("drag_kinematic", GrainDrive::kinematic, kinematic_steps);
  std::printf("top row's lag behind the wheel: velocity_reset %.3g m over %zu steps, kinematic "
              "%.3g m over %zu steps\n",
              reset_lag, reset_steps, kinematic_lag, kinematic_steps);
  EXPECT_GT(reset_steps, 1000u);
  EXPECT_GT(kinematic_steps, 1000u);
  EXPECT_GT(std::abs(reset_lag), 1e-9); // the specimen pushes the row back: it lags
  EXPECT_LT(std::abs(kinematic_lag), 1e-12 * double(kinematic_steps));
  // The drag is in the checkpoint's fingerprint; the thesis's rule leaves the case text as it
  // was before the option existed.
  G65Case c = load("drag_fp", small_case());
  EXPECT_EQ(canonical_case_text(c).find("drive"), std::string::npos);
  const std::uint64_t reset = AbrasionSim(c).fingerprint();
  c.drive = GrainDrive::kinematic;
  EXPECT_NE(AbrasionSim(c).fingerprint(), reset);
  EXPECT_NE(canonical_case_text(c).find("drive=kinematic"), std::string::npos);
}

// A grain's top row and its state after the previous step, for the drag tests' step-by-step
// checks.
struct TopRow {
  std::vector<std::size_t> sites;
  std::vector<double> x0, vx0, fx0;
  explicit TopRow(const Body& g) {
    for (int i = 0; i < g.nx; ++i)
      sites.push_back(g.site(i, g.ny - 1));
    x0.resize(sites.size());
    vx0.resize(sites.size());
    fx0.resize(sites.size());
  }
  bool whole(const Lattice& lat) const {
    for (std::size_t s : sites)
      if (!lat.active[s])
        return false;
    return true;
  }
  void remember(const Lattice& lat) {
    for (std::size_t k = 0; k < sites.size(); ++k) {
      x0[k] = lat.x[sites[k]];
      vx0[k] = lat.vx[sites[k]];
      fx0[k] = lat.fx[sites[k]];
    }
  }
};

// One grain under the given frictional drag, its load ramped in over 20 spacings, watched at
// every step.
G65Case friction_case(const std::string& name, const char* drive, double mu) {
  G65Case c = load(name, small_case("", fmt::format("entry_ramp_spacings = 20.0\ndrive = \"{}\"\n"
                                                    "friction = {}\n",
                                                    drive, mu)));
  c.grains = 1;
  c.checkpoint_every = 1;
  EXPECT_EQ(to_string(c.drive), std::string(drive));
  EXPECT_EQ(c.drag_friction, mu);
  return c;
}

// The row friction drive grips the top row as a whole: while held, the row's centre of mass
// advances by exactly V dt (the grip's force is shared in proportion to the sites' masses, so
// it changes no site's motion relative to another), and its sites do move relative to one
// another, which 'friction' (every site at V) does not allow.
TEST(Abrasion, RowFrictionDriveHoldsTheRowsCentreOfMassAndLetsItsSitesMove) {
  const double mu = 0.5;
  G65Case c = friction_case("drag_friction_row", "friction_row", mu);
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  const Body& g = lat.bodies[1];
  const double V = c.speed_m_s, dt = sim.dt_s();
  TopRow top(g);
  const std::vector<std::size_t>& row = top.sites;
  const std::vector<double>&x0 = top.x0, &vx0 = top.vx0, &fx0 = top.fx0;
  double M = 0.0;
  for (std::size_t r : row)
    M += lat.mass[r];
  bool have_before = false;
  std::size_t held = 0, other = 0, relative = 0;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    const bool whole = sim.current_pass() == 0 && top.whole(lat);
    if (have_before && whole) {
      double R = 0.0, v = 0.0;
      for (std::size_t k = 0; k < row.size(); ++k) {
        R += fx0[k];
        v += lat.mass[row[k]] * vx0[k] / M;
      }
      if (std::abs(v - V) <= 1e-9 * V && std::abs(R) <= mu * sim.wheel_force_N()) {
        ++held;
        double com = 0.0, lo = INFINITY, hi = -INFINITY;
        for (std::size_t k = 0; k < row.size(); ++k) {
          const double dx = lat.x[row[k]] - x0[k];
          com += lat.mass[row[k]] * dx / M;
          lo = std::min(lo, dx);
          hi = std::max(hi, dx);
        }
        EXPECT_NEAR(com, V * dt, 1e-15) << "step " << sim.total_steps();
        relative += hi - lo > 1e-3 * V * dt ? 1 : 0;
      } else {
        ++other;
      }
    }
    have_before = whole;
    top.remember(lat);
  };
  ASSERT_TRUE(sim.run(cb));
  std::printf("row friction, mu %.2g: held %zu steps (sites moving apart in %zu), other %zu\n", mu,
              held, relative, other);
  EXPECT_GT(held, 100u);
  EXPECT_GT(relative, 10u);
  // It is its own drag in the case's fingerprint.
  const std::uint64_t fp = sim.fingerprint();
  c.drive = GrainDrive::friction;
  EXPECT_NE(AbrasionSim(c).fingerprint(), fp);
}

// The guided drive moves every site of the grain, not only its top row, at exactly the wheel
// speed horizontally, so the grain cannot shear or tip (the dynamic-versus-static check's
// counterpart of the static problem's guided grain); vertically it is free and pressed.
TEST(Abrasion, GuidedDriveMovesEveryGrainSiteAtExactlyTheWheelSpeed) {
  G65Case c =
      load("drag_guided", small_case("", "entry_ramp_spacings = 20.0\ndrive = \"guided\"\n"));
  c.grains = 1;
  ASSERT_EQ(c.drive, GrainDrive::guided);
  c.checkpoint_every = 1;
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  const Body& g = lat.bodies[1];
  const double V = c.speed_m_s, dt = sim.dt_s();
  std::vector<double> x_before(g.size()), y_start(g.size());
  for (std::size_t k = 0; k < g.size(); ++k)
    y_start[k] = lat.y[g.first_site + k];
  bool have_before = false;
  std::size_t checked = 0;
  double largest_dy = 0.0;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    bool whole = true;
    for (std::size_t k = 0; k < g.size(); ++k)
      whole = whole && lat.active[g.first_site + k];
    if (have_before && whole && sim.current_pass() == 0) {
      for (std::size_t k = 0; k < g.size(); ++k) {
        EXPECT_NEAR(lat.x[g.first_site + k] - x_before[k], V * dt, 1e-15) << "site " << k;
        largest_dy = std::max(largest_dy, std::abs(lat.y[g.first_site + k] - y_start[k]));
      }
      ++checked;
    }
    have_before = whole && sim.current_pass() == 0;
    for (std::size_t k = 0; k < g.size(); ++k)
      x_before[k] = lat.x[g.first_site + k];
  };
  EXPECT_TRUE(sim.run(cb));
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(largest_dy, 0.0); // pressed: it moves vertically
  // It cannot lean: its rows advance by the same V dt at every step.
  EXPECT_LT(sim.passes().front().grain_max_lean_spacings, 1e-9);
  const std::uint64_t guided = sim.fingerprint();
  c.drive = GrainDrive::kinematic;
  EXPECT_NE(AbrasionSim(c).fingerprint(), guided);
}

// The friction drive is Coulomb's law between the rubber and the grain's top row, checked at
// every step of a pass (the grain whole): a row moving with the wheel stays with it (advances by
// exactly V dt) while the force that takes is within mu N, N the wheel's load on the grain;
// otherwise every site's velocity changes by dt (f + mu N / n towards the wheel's speed) / m,

// Where the grain went: a guided grain advances exactly V dt per step, so its centre travels
// the pass's steps times V dt (to rounding), and on an intact specimen the worn-surface depth
// limit never takes its load off.
TEST(Abrasion, GrainTravelIsTheWheelsTravelForAGuidedGrain) {
  G65Case c =
      load("travel_guided", small_case("", "entry_ramp_spacings = 20.0\ndrive = \"guided\"\n"));
  c.grains = 1;
  c.load_N = 20.0; // light enough to stay whole
  AbrasionSim sim(c);
  ASSERT_TRUE(sim.run({}));
  const PassResult& p = sim.passes().front();
  ASSERT_EQ(p.sand_lost_sites, 0u);
  const double wheel = double(p.steps) * c.speed_m_s * sim.dt_s() / c.lattice.l0_m;
  EXPECT_NEAR(p.grain_travel_spacings, wheel, 1e-9 * wheel);
  EXPECT_GE(wheel, double(c.nx - 2 - c.grain_n)); // the path: to the fixed right column
  EXPECT_EQ(p.unloaded_steps, 0u);
  EXPECT_EQ(p.unloaded_pct(), 0.0);
}

// The depth limit's unloaded steps are the steps at which the wheel pressed the grain with
// nothing although its load there is not zero: here every step at which its top row is below
// the original surface (depth_limit = "surface"), the specimen's top four rows removed first
// so that the grain, loaded at once, is pressed down past it.
TEST(Abrasion, UnloadedStepsAreTheStepsTheDepthLimitTookTheLoadOff) {
  G65Case c = load("unloaded", small_case("", "depth_limit = \"surface\"\n"));
  c.grains = 1;
  c.checkpoint_every = 1;
  AbrasionSim sim(c);
  auto& lat = const_cast<Lattice&>(sim.lattice()); // the test's way in, as above
  const Body& b = lat.bodies[0];
  std::vector<std::size_t> top_rows;
  for (int j = b.ny - 4; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i)
      top_rows.push_back(b.site(i, j));
  remove_sites(lat, top_rows);
  std::size_t zero_force = 0, steps = 0;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    if (sim.current_pass() == 0) { // the pass's steps; the last one ends it
      ++steps;
      zero_force += sim.wheel_force_N() == 0.0;
    }
  };
  ASSERT_TRUE(sim.run(cb));
  const PassResult& p = sim.passes().front();
  EXPECT_EQ(steps + 1, p.steps);
  EXPECT_GT(p.unloaded_steps, p.steps / 2);
  // The last step ends the pass before the callback can see its force.
  EXPECT_GE(p.unloaded_steps, zero_force);
  EXPECT_LE(p.unloaded_steps, zero_force + 1);
  EXPECT_DOUBLE_EQ(p.unloaded_pct(), 100.0 * double(p.unloaded_steps) / double(p.steps));
  EXPECT_TRUE(std::isfinite(p.grain_travel_spacings));
}
// Newton with the sliding force, until the row is back at the wheel's speed. Both happen.
TEST(Abrasion, FrictionDriveHoldsWithinTheFrictionLimitAndSlidesBeyond) {
  const double mu = 0.5;
  G65Case c = friction_case("drag_friction", "friction", mu);
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  const Body& g = lat.bodies[1];
  const double V = c.speed_m_s, dt = sim.dt_s();
  TopRow top(g);
  const std::vector<std::size_t>& row = top.sites;
  const std::vector<double>&x0 = top.x0, &vx0 = top.vx0, &fx0 = top.fx0;
  bool have_before = false;
  std::size_t held = 0, sliding = 0, caught_up = 0;
  AbrasionCallbacks cb;
  cb.checkpoint = [&] {
    const bool whole = sim.current_pass() == 0 && top.whole(lat);
    if (have_before && whole) {
      const double N = sim.wheel_force_N(); // the load of the step just taken
      bool with_wheel = true;
      double R = 0.0, v = 0.0;
      for (std::size_t k = 0; k < row.size(); ++k) {
        with_wheel = with_wheel && vx0[k] == V;
        R += fx0[k];
        v += vx0[k] / double(row.size());
      }
      if (with_wheel && std::abs(R) <= mu * N) {
        ++held;
        for (std::size_t k = 0; k < row.size(); ++k) {
          EXPECT_EQ(lat.vx[row[k]], V);
          EXPECT_NEAR(lat.x[row[k]] - x0[k], V * dt, 1e-15);
        }
      } else {
        ++sliding;
        const double towards = with_wheel ? (R < 0.0 ? 1.0 : -1.0) : (v < V ? 1.0 : -1.0);
        bool back_with_wheel = true;
        for (std::size_t s : row)
          back_with_wheel = back_with_wheel && lat.vx[s] == V;
        double v_newton = 0.0;
        for (std::size_t k = 0; k < row.size(); ++k) {
          const double expected =
              vx0[k] + dt * (fx0[k] + towards * mu * N / double(row.size())) / lat.mass[row[k]];
          v_newton += expected / double(row.size());
          if (!back_with_wheel) {
            EXPECT_NEAR(lat.vx[row[k]], expected, 1e-9 * V) << "step " << sim.total_steps();
          }
        }
        if (back_with_wheel) { // only once the sliding force has brought it to the wheel speed
          ++caught_up;
          EXPECT_TRUE(towards > 0.0 ? v_newton >= V : v_newton <= V);
        }
      }
    }
    have_before = whole;
    top.remember(lat);
  };
  ASSERT_TRUE(sim.run(cb));
  std::printf("friction drive, mu %.2g: held %zu steps, sliding %zu (caught up %zu times)\n", mu,
              held, sliding, caught_up);
  EXPECT_GT(held, 100u);
  EXPECT_GT(sliding, 100u);
  EXPECT_GT(caught_up, 0u);
}

// A state that turns non-finite mid-run (here: one velocity set to NaN behind the engine's
// back) stops the run at the next wear check with the quantity and the site named, instead of
// counting wear on it and finishing with exit 0 (issue 19 #1).
TEST(Abrasion, NonFiniteStateStopsTheRunNamingIt) {
  AbrasionSim sim(load("nan_state", small_case()));
  auto& lat = const_cast<Lattice&>(sim.lattice()); // the test's way in; nothing else mutates it
  lat.vy[7] = std::numeric_limits<double>::quiet_NaN();
  try {
    sim.run({});
    ADD_FAILURE() << "a NaN state ran to the end";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the state is not finite at pass 1"), std::string::npos) << m;
    EXPECT_NE(m.find("site 7 (specimen site (7, 0))"), std::string::npos) << m;
  }
}

// Runs the case until its first checkpoint, stops it there and returns that checkpoint.
std::string checkpoint_of_stopped_run(const G65Case& c) {
  AbrasionSim first(c);
  std::atomic<bool> stop{false};
  std::string bytes;
  AbrasionCallbacks cb;
  cb.stop = &stop;
  cb.checkpoint = [&] {
    bytes = first.checkpoint_bytes();
    stop = true;
  };
  EXPECT_FALSE(first.run(cb));
  EXPECT_FALSE(bytes.empty());
  return bytes;
}

TEST(Abrasion, ResumeFromCheckpointIsBitIdentical) {
  const G65Case c = load("resume", small_case());
  AbrasionSim straight(c);
  ASSERT_TRUE(straight.run({}));

  // Stop mid-way through the second pass, checkpoint, restore into a fresh simulation.
  G65Case cc = c;
  cc.checkpoint_every = long(straight.steps_per_pass_estimate() + 333);
  AbrasionSim resumed(cc);
  resumed.restore_checkpoint(checkpoint_of_stopped_run(cc), "test.ckpt");
  EXPECT_EQ(resumed.current_pass(), 1);
  ASSERT_TRUE(resumed.run({}));
  expect_same(snapshot(straight), snapshot(resumed));
}

// A finished run's final state continues into a case that asks more grains, to the bits of a
// straight run of as many; a state with more passes than a case asks is refused.
TEST(Abrasion, FinishedRunExtendsToMoreGrainsBitIdentical) {
  const G65Case two = load("extend", small_case());
  G65Case three = two;
  three.grains = 3;
  AbrasionSim straight(three);
  ASSERT_TRUE(straight.run({}));

  AbrasionSim first(two);
  ASSERT_TRUE(first.run({}));
  EXPECT_EQ(first.fingerprint(), straight.fingerprint());
  AbrasionSim extended(three);
  extended.restore_checkpoint(first.checkpoint_bytes(), "final.ckpt");
  EXPECT_EQ(extended.current_pass(), 2);
  ASSERT_TRUE(extended.run({}));
  expect_same(snapshot(straight), snapshot(extended));
  ASSERT_EQ(extended.passes().size(), 3u);
  EXPECT_EQ(extended.passes()[2].worn_sites, straight.passes()[2].worn_sites);
  EXPECT_EQ(extended.passes()[2].broken_bonds, straight.passes()[2].broken_bonds);

  AbrasionSim shorter(two);
  try {
    shorter.restore_checkpoint(straight.checkpoint_bytes(), "long.ckpt");
    ADD_FAILURE() << "a 3-pass state restored into a 2-grain case";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 3 finished passes and this case asks 2 grains"),
              std::string::npos)
        << e.what();
  }
}

TEST(Abrasion, DamagedOrForeignCheckpointRefused) {
  const G65Case c = load("refuse", small_case());
  AbrasionSim sim(c);
  const std::string good = sim.checkpoint_bytes();
  std::string bad = good;
  bad[bad.size() / 2] ^= 0x5a;
  AbrasionSim other(c);
  try {
    other.restore_checkpoint(bad, "run/checkpoint.bin");
    FAIL() << "a damaged checkpoint was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run/checkpoint.bin"), std::string::npos) << e.what();
  }
  EXPECT_THROW(other.restore_checkpoint(good.substr(0, good.size() - 100), "x"), InputError);
  EXPECT_THROW(other.restore_checkpoint("not a checkpoint at all", "x"), InputError);
  const G65Case c2 = load("refuse2", small_case("", "load_sharing = 2000.0\n"));
  AbrasionSim foreign(c2);
  try {
    foreign.restore_checkpoint(good, "x");
    FAIL() << "a checkpoint of another case was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("different case"), std::string::npos) << e.what();
  }
}

// The case run to its end on 'threads' threads.
Snapshot run_on_threads(const G65Case& c, int threads) {
  const int before = max_threads();
  set_threads(threads);
  AbrasionSim sim(c);
  sim.run({});
  set_threads(before);
  return snapshot(sim);
}

TEST(Abrasion, SameResultForAnyThreadCount) {
  const G65Case c = load("threads", small_case());
  expect_same(run_on_threads(c, 1), run_on_threads(c, 2));
}

// A periodic specimen (specimen.sides = "periodic"): no side columns are fixed, its seam's bonds
// close every row, each grain starts at its own seeded place along the period, and the load is
// taken where the grain would be on a fixed-sided window (load_position_m).
TEST(Abrasion, PeriodicSpecimenHasNoSidesAndSpreadsTheStarts) {
  std::string text = small_case();
  text.replace(text.find("ny = 12\n"), 8, "ny = 12\nsides = \"periodic\"\n");
  const G65Case c = load("periodic_build", text);
  ASSERT_EQ(c.sides, SpecimenSides::periodic);
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  const Body& sp = lat.bodies[AbrasionSim::kSpecimen];
  EXPECT_EQ(sp.nx, c.nx); // no side layers
  EXPECT_EQ(sp.ny, c.ny + c.absorbing_layer_sites);
  EXPECT_TRUE(sp.periodic_x);
  EXPECT_DOUBLE_EQ(lat.period_x_m, c.nx * c.lattice.l0_m);
  for (int j = 1; j < sp.ny; ++j)
    EXPECT_EQ(lat.fix[sp.site(0, j)] | lat.fix[sp.site(sp.nx - 1, j)], 0) << "row " << j;
  for (int i = 0; i < sp.nx; ++i)
    EXPECT_EQ(lat.fix[sp.site(i, 0)], kFixXY);
  // The absorbing layer under it only: a middle row's first and middle columns alike.
  ASSERT_FALSE(lat.damping_1_s.empty());
  EXPECT_EQ(lat.damping_1_s[sp.site(0, 20)], 0.0);
  EXPECT_GT(lat.damping_1_s[sp.site(0, 2)], 0.0);
  EXPECT_EQ(lat.damping_1_s[sp.site(0, 2)], lat.damping_1_s[sp.site(c.nx / 2, 2)]);
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < 50; ++k) {
    const double s = sim.grain_shift_m(k);
    EXPECT_GE(s, 0.0);
    EXPECT_LT(s, lat.period_x_m);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  EXPECT_GT(hi - lo, 0.8 * lat.period_x_m) << "the starts spread over the period";
}

// On a periodic specimen a guided grain travels the wheel's travel across the seam, the wheel
// presses it all the way (the worn-surface reference of an intact specimen), and a heavier
// run wears: the same checks as on fixed sides.
TEST(Abrasion, PeriodicGuidedGrainCrossesTheSeam) {
  std::string text = small_case("", "entry_ramp_spacings = 20.0\ndrive = \"guided\"\n");
  text.replace(text.find("ny = 12\n"), 8, "ny = 12\nsides = \"periodic\"\n");
  G65Case c = load("periodic_travel", text);
  c.grains = 3;
  c.load_N = 20.0;
  AbrasionSim sim(c);
  ASSERT_TRUE(sim.run({}));
  const double P = sim.lattice().period_x_m, l0 = c.lattice.l0_m;
  int crossed = 0;
  for (int k = 0; k < c.grains; ++k) {
    const PassResult& p = sim.passes()[std::size_t(k)];
    ASSERT_EQ(p.sand_lost_sites, 0u);
    const double wheel = double(p.steps) * c.speed_m_s * sim.dt_s() / l0;
    EXPECT_NEAR(p.grain_travel_spacings, wheel, 1e-9 * wheel);
    EXPECT_EQ(p.unloaded_steps, 0u);
    // The grain's first column starts over column 1 plus the shift; past the period's right
    // edge (column nx - 1 plus half a spacing) it is over the seam.
    const double start = (-0.5 * (c.nx - 1) + 1.0) * l0 + sim.grain_shift_m(k);
    crossed += start + (wheel + c.grain_n) * l0 > 0.5 * P;
  }
  EXPECT_GE(crossed, 1) << "some grain must cross the seam";
}

TEST(Abrasion, PeriodicRunIsTheSameForAnyThreadCountAndResumes) {
  std::string text = small_case();
  text.replace(text.find("ny = 12\n"), 8, "ny = 12\nsides = \"periodic\"\n");
  const G65Case c = load("periodic_threads", text);
  const Snapshot one = run_on_threads(c, 1);
  expect_same(one, run_on_threads(c, 2));
  EXPECT_GT(one.worn, 0u) << "130 N on Al 6061 must wear";

  G65Case cc = c;
  cc.checkpoint_every = long(AbrasionSim(c).steps_per_pass_estimate() + 333);
  AbrasionSim resumed(cc);
  resumed.restore_checkpoint(checkpoint_of_stopped_run(cc), "periodic.ckpt");
  ASSERT_TRUE(resumed.run({}));
  expect_same(one, snapshot(resumed));
}

// A grain never starts inside the specimen: over a site raised by earlier passes it is lifted
// until its nearest specimen site is exactly at the contact range (touching), and over an
// intact surface it is not lifted at all. On fixed and on periodic sides alike.
TEST(Abrasion, AGrainNeverStartsInsideTheSpecimen) {
  for (const char* sides : {"fixed", "periodic"}) {
    std::string text = small_case();
    text.replace(text.find("ny = 12\n"), 8, std::string("ny = 12\nsides = \"") + sides + "\"\n");
    for (const double raise : {0.0, 0.45}) {
      G65Case c = load(std::string("start_lift_") + sides, text);
      c.grains = 1;
      c.max_steps_per_pass = 5;
      c.movie_pass = 1;
      AbrasionSim sim(c);
      auto& lat = const_cast<Lattice&>(sim.lattice()); // the test's way in, as above
      const Body& sp = lat.bodies[AbrasionSim::kSpecimen];
      const Body& g = lat.bodies[AbrasionSim::kGrain];
      // Raise the top site under the grain's middle column where it will start.
      const double xg = lat.X[g.site(1, 0)] + sim.grain_shift_m(0);
      int under = 0;
      double best = INFINITY;
      for (int i = 0; i < sp.nx; ++i) {
        const double d = std::abs(lat.nearest_image_dx(lat.X[sp.site(i, sp.ny - 1)] - xg));
        if (d < best) {
          best = d;
          under = i;
        }
      }
      lat.y[sp.site(under, sp.ny - 1)] += raise * c.lattice.l0_m;
      double nearest = INFINITY;
      AbrasionCallbacks cb;
      cb.frame = [&](int, std::size_t step, double) {
        if (step != 0)
          return;
        for (std::size_t p = g.first_site; p < g.first_site + g.size(); ++p)
          for (std::size_t q = sp.first_site; q < sp.first_site + sp.size(); ++q)
            nearest = std::min(nearest, std::hypot(lat.nearest_image_dx(lat.x[p] - lat.x[q]),
                                                   lat.y[p] - lat.y[q]));
      };
      ASSERT_TRUE(sim.run(cb));
      const double lift = sim.passes().front().start_lift_spacings;
      if (raise == 0.0) {
        EXPECT_EQ(lift, 0.0) << sides;
      } else {
        EXPECT_GT(lift, 0.0) << sides;
        EXPECT_LE(lift, raise + 1e-12) << sides;
        EXPECT_NEAR(nearest, c.lattice.l0_m, 1e-9 * c.lattice.l0_m) << sides;
      }
      EXPECT_GE(nearest, c.lattice.l0_m * (1.0 - 1e-9)) << sides;
    }
  }
}

TEST(Abrasion, SeedChangesTheEntryButIsReproducible) {
  AbrasionSim a(load("seed_a", small_case("[run]\nseed = 7\n")));
  AbrasionSim b(load("seed_b", small_case("[run]\nseed = 7\n")));
  AbrasionSim c(load("seed_c", small_case("[run]\nseed = 8\n")));
  a.run({});
  b.run({});
  c.run({});
  expect_same(snapshot(a), snapshot(b));
  EXPECT_NE(snapshot(a).x, snapshot(c).x);
}

TEST(G65Case, SweepExpandsInKeyOrder) {
  const G65File f = read_g65_case(
      write_case("sweep", small_case("[sweep]\nload_N = [50.0, 100.0]\nseed = [1, 2, 3]\n"))
          .string());
  ASSERT_EQ(f.runs.size(), 6u);
  EXPECT_EQ(f.runs[0].name, "load_N-50_seed-1");
  EXPECT_EQ(f.runs[5].name, "load_N-100_seed-3");
  EXPECT_EQ(f.runs[4].c.load_N, 100.0);
  EXPECT_EQ(f.runs[4].c.seed, 2u);
}

void expect_error(const std::string& name, const std::string& text, const std::string& key,
                  const std::string& phrase) {
  try {
    read_g65_case(write_case(name, text).string());
    FAIL() << name << ": accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(phrase), std::string::npos) << m;
    EXPECT_NE(m.find(".toml"), std::string::npos) << m; // names the file
  }
}

TEST(G65Case, BadInputNamesKeyValueAndRange) {
  expect_error("unknown", small_case("", "rim_colour = 3\n"), "wheel.rim_colour", "unknown key");
  expect_error("negative", small_case("", "rubber_E_Pa = -5.0\n"), "wheel.rubber_E_Pa",
               "must be in [100000, 1e+09]");
  expect_error("sweep_key", small_case("[sweep]\ncolour = [1]\n"), "sweep.colour",
               "not a sweepable key");
  expect_error("sweep_value", small_case("[sweep]\nload_N = [50.0, -1.0]\n"), "sweep.load_N",
               "must be > 0");
  // The line of the bad item itself, in an array written over several lines (issue 19 #12).
  expect_error("sweep_line", small_case("[sweep]\nload_N = [50.0,\n  -1.0]\n"),
               ".toml:20: key 'sweep.load_N' = -1", "must be > 0");
  std::string many = small_case();
  many.replace(many.find("grains = 2"), 10, "grains = 100001");
  expect_error("grains_range", many, ".toml:12: key 'sand.grains' = 100001",
               "must be an integer in [1, 100000]");
  expect_error("sweep_empty", small_case("[sweep]\nload_N = []\n"), "sweep.load_N",
               "non-empty array");
  std::string auto_nx = small_case();
  auto_nx.replace(auto_nx.find("nx = 24\n"), 8, "nx = \"auto\"\n");
  expect_error("nx_word", auto_nx, "specimen.nx", "must be one of \"contact\"");
  std::string real_nx = small_case();
  real_nx.replace(real_nx.find("nx = 24\n"), 8, "nx = 24.5\n");
  expect_error("nx_number", real_nx, "specimen.nx", "or \"contact\"");
  expect_error("material", small_case("[sweep]\nmaterial = [\"Al6061\", \"Adamantium\"]\n"),
               "material", "known: Al6061");
  const std::string thesis = std::string("problem = \"g65\"\npreset = \"thesis\"\nmaterials = \"") +
                             MSDM_SOURCE_DIR +
                             "/cases/materials.toml\"\n[specimen]\nmaterial = "
                             "\"D2\"\n";
  expect_error("thesis_lattice", thesis + "[lattice]\nspacing_m = 1e-4\n", "lattice",
               "unknown key");
  expect_error("thesis_load", thesis + "[wheel]\nrelative_load = 3.6\n", "wheel.relative_load",
               "must be in (0, 3.5]");
  expect_error("thesis_wide", thesis + "nx = 60\n[wheel]\nrelative_load = 2.0\n",
               "wheel.relative_load", "exceeds half the specimen");
  // The time step is checked against the lattice's stable limit when the run is built.
  try {
    AbrasionSim sim(load("big_dt", small_case("[run]\ndt_s = 1.0\n")));
    FAIL() << "dt above the stable limit accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.dt_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("stable limit"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace msdm
