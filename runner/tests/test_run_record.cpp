// A run's record (runner/include/msdm_runner/run_record.hpp) written as summary.json and read
// back is the same record, field by field; a real run's summary.json reads into a record that
// writes the same file again; a file that is not a record is refused naming file and key.
#include "msdm_runner/run_record.hpp"

#include "fresh_run.hpp"
#include "msdm/case_spec.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <sstream>

namespace msdm::runner {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

Material material(const std::string& name, double scale) {
  Material m;
  m.name = name;
  m.E_Pa = 70e9 * scale;
  m.sigma_y_Pa = 300e6 * scale;
  m.sigma_T_Pa = 350e6 * scale;
  m.eps_f = 0.15 * scale;
  m.eps_T = 0.12 * scale;
  m.rho_kg_m3 = 2700 * scale;
  m.poisson = 0.33;
  m.brittle = scale > 1.5;
  m.hardness_HRC = 21 * scale;
  m.source = "a test";
  return m;
}

// A physical run's record with a distinct value in every field, so a field written under one
// key and read from another cannot pass.
RunRecord physical_record() {
  RunRecord r;
  r.tool = "msdm run";
  r.version = "0.1.0+test";
  r.preset = Preset::physical;
  r.case_file = "cases/g65/a.toml";
  r.materials_file = "cases/materials.toml";
  r.run = "load_N-50";
  r.swept = {{"load_N", "50"}, {"seed", "2"}};
  r.inputs = {{"problem", "g65"}, {"wheel", {{"load_N", 50.0}}}};
  CalibrationRecord& k = r.calibration;
  k.load_sharing = 3000;
  k.mass_scale = 250;
  k.wheel_radius_m = 0.1143;
  k.wheel_width_m = 0.0127;
  k.rubber_E_Pa = 6.6e6;
  k.dt_safety = 0.5;
  k.depth_limit = DepthLimit::worn_surface;
  k.boundary = SpecimenBoundary::absorbing;
  k.sand = material("silica_sand", 2.0);
  r.threads = 2;
  r.specimen = material("Al6061", 1.0);
  r.lattice = {Stencil::moore,
               PlaneMode::stress,
               SurfaceRule::node_based,
               1e-4,
               2e-4,
               250,
               {109, 57},
               3,
               240};
  r.wheel = {50.0, 0.5, 2.39, 0.013, 3.8e5, 34.2, DepthLimit::bands};
  r.time = {6.9e-8, 1.4e-7, 0.5, 63293, 15190320};
  r.diagnostics = {0.0085, 312.7, 0.0076};
  r.wear = {"clusters", 1037, 662, 3, 0, 1.037, "mm^3", 88.5, 4464, 5, 6};
  r.microstructure = {"SiC", 0.1, 0.098, 2, 1e9, 77};
  r.passes = {{63293, 10, 4, 0, 88.9, 0.13, 76}, {63294, 13, 9, 1, 87.0, 0.14, 72}};
  r.seed = 2;
  RateRecord& w = r.wear_rate.emplace();
  w.rate = {0.227, 0.066, 0.0151, 240, 47, 13, false, 0.002, 0.001, false, 70, 0.03};
  w.unit = "mm^3/m";
  w.method = "the test's";
  w.by_passes = {{6, 2, 1.08, std::numeric_limits<double>::infinity(), true},
                 {240, 47, 0.227, 0.066, false}};
  r.total_s = 3665.9; // a resumed run: 1200.4 s in its last invocation
  r.this_invocation_s = 1200.4;
  r.per_pass_s = 15.27;
  r.files = {"summary.json", "passes.csv"};
  return r;
}

RunRecord round_trip(const RunRecord& r) {
  return from_summary_json(json::parse(to_summary_json(r).dump(2)), "summary.json");
}

TEST(RunRecord, WrittenAndReadBackFieldByField) {
  const RunRecord r = physical_record();
  const RunRecord back = round_trip(r);
  EXPECT_TRUE(back == r);
  // Field groups one by one, so a failure says where.
  EXPECT_TRUE(back.calibration == r.calibration);
  EXPECT_TRUE(back.specimen == r.specimen);
  EXPECT_TRUE(back.lattice == r.lattice);
  EXPECT_TRUE(back.wheel == r.wheel);
  EXPECT_TRUE(back.time == r.time);
  EXPECT_TRUE(back.diagnostics == r.diagnostics);
  EXPECT_TRUE(back.wear == r.wear);
  EXPECT_TRUE(back.microstructure == r.microstructure);
  EXPECT_TRUE(back.passes == r.passes);
  EXPECT_TRUE(back.wear_rate == r.wear_rate);
  EXPECT_EQ(back.swept, r.swept);
  EXPECT_EQ(back.inputs, r.inputs);
}

// The wheel's drag and the friction drag's coefficient: written and read back; null (0 in the
// record) for the other drags; a summary written before the drag was recorded reads as the
// velocity reset.
TEST(RunRecord, TheDragAndItsFrictionCoefficientRoundTrip) {
  RunRecord r = physical_record();
  r.calibration.drive = GrainDrive::friction;
  r.calibration.drag_friction = 0.7;
  json j = to_summary_json(r);
  EXPECT_EQ(j["calibration"]["drive"], "friction");
  EXPECT_EQ(j["calibration"]["drag_friction"], 0.7);
  EXPECT_TRUE(round_trip(r) == r);
  r.calibration.drive = GrainDrive::kinematic;
  r.calibration.drag_friction = 0.0;
  j = to_summary_json(r);
  EXPECT_TRUE(j["calibration"]["drag_friction"].is_null());
  EXPECT_TRUE(round_trip(r) == r);
  j["calibration"].erase("drive");
  j["calibration"].erase("drag_friction");
  const RunRecord old = from_summary_json(j, "old_summary.json");
  EXPECT_EQ(old.calibration.drive, GrainDrive::velocity_reset);
  EXPECT_EQ(old.calibration.drag_friction, 0.0);
}

TEST(RunRecord, TheReplicasRecordHasItsOwnKeys) {
  RunRecord r = physical_record();
  r.preset = Preset::thesis_code;
  r.calibration = {};
  r.calibration.units = "the program's";
  r.calibration.input_line = "0.3 1 2";
  r.calibration.note = "a replica";
  r.lattice = {Stencil::von_neumann,
               PlaneMode::strain,
               SurfaceRule::uniform,
               1.0,
               0.0,
               0.0,
               {109, 57},
               3,
               40};
  r.wheel = {0.0, 0.5, 8.0, 0.0, 0.0, 0.0, DepthLimit::surface};
  r.time = {0.0025, 0.0, 0.0, 0, 12000};
  r.wear.cluster_sites = 33;
  r.passes.clear();
  r.wear_rate.reset();
  r.per_pass_s = 0.0;
  r.this_invocation_s = 0.0; // no resume: the total alone
  r.thesis_code = {{"ed", 12}, {"end", "E1"}};
  const json j = to_summary_json(r);
  EXPECT_FALSE(j.contains("passes"));
  EXPECT_FALSE(j.contains("wear_rate"));
  EXPECT_FALSE(j["lattice"].contains("mass_scale"));
  EXPECT_EQ(j["wear"]["cluster_sites"], 33);
  // Diagnostics the replica does not compute are null and read back as NaN.
  r.diagnostics = {std::nan(""), std::nan(""), std::nan("")};
  RunRecord back = round_trip(r);
  EXPECT_TRUE(std::isnan(back.diagnostics.ke_ie_ratio));
  EXPECT_TRUE(to_summary_json(back)["diagnostics"]["ke_ie_ratio"].is_null());
  r.diagnostics = back.diagnostics = {};
  EXPECT_TRUE(back == r);
}

// A summary written before timings_s.this_invocation existed gave the last invocation as the
// total: read back, the last invocation is that total.
TEST(RunRecord, ASummaryWithoutThisInvocationReadsTheTotalAsIt) {
  json j = to_summary_json(physical_record());
  j["timings_s"].erase("this_invocation");
  const RunRecord back = from_summary_json(j, "summary.json");
  EXPECT_EQ(back.total_s, 3665.9);
  EXPECT_EQ(back.this_invocation_s, 3665.9);
  // The key's presence decides, not its value: a written 0 stays 0.
  j["timings_s"]["this_invocation"] = 0.0;
  EXPECT_EQ(from_summary_json(j, "summary.json").this_invocation_s, 0.0);
}

// A summary.json the engine wrote reads into a record that writes the same document again: no
// key the run writes is lost on the way through the record.
TEST(RunRecord, ARunsSummaryReadsAndWritesTheSameDocument) {
  const fs::path out = test::run_case_text("run_record", test::kSmallPhysicalCase);

  std::ifstream in(out / "summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  const json written = json::parse(text.str());
  const std::optional<RunRecord> r = read_run_record(out);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(to_summary_json(*r), written);
  EXPECT_EQ(r->passes.size(), 2u);
  EXPECT_EQ(r->microstructure.reinforcement, "SiC");
  EXPECT_EQ(r->wear.worn_sites, written["wear"]["worn_sites"].get<std::size_t>());
  EXPECT_FALSE(read_run_record(out.parent_path()).has_value()); // no summary.json: not finished
}

TEST(RunRecord, AFileThatIsNotARecordIsRefusedNamingFileAndKey) {
  const json good = to_summary_json(physical_record());
  auto error_of = [](const json& j) {
    try {
      (void)from_summary_json(j, "runs/x/summary.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  json missing = good;
  missing["wear"].erase("worn_sites");
  EXPECT_EQ(error_of(missing).find("runs/x/summary.json: key wear.worn_sites is missing"), 0u)
      << error_of(missing);
  json mistyped = good;
  mistyped["passes"][1]["steps"] = "many";
  EXPECT_NE(error_of(mistyped).find("key passes[1].steps holds \"many\""), std::string::npos)
      << error_of(mistyped);
  json unknown = good;
  unknown["lattice"]["surface"] = "sticky";
  EXPECT_NE(error_of(unknown).find("lattice.surface holds 'sticky'"), std::string::npos)
      << error_of(unknown);
  json other = good;
  other["problem"] = "pressed_sand";
  EXPECT_NE(error_of(other).find("not a rubber-wheel run"), std::string::npos);
  // Keys that summaries before the rate's later fields lack keep their defaults.
  json older = good;
  for (const char* k : {"u_stat", "run_in_settled", "late_run_in_passes", "u_run_in",
                        "drift_per_batch", "drift_ci95_half", "by_passes"})
    older["wear_rate"].erase(k);
  EXPECT_EQ(error_of(older), "(accepted)");
}

} // namespace
} // namespace msdm::runner
