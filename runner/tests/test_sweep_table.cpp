// sweep.csv: the declared columns are what the writer writes and the reader reads, once each.
#include "msdm_runner/sweep_table.hpp"

#include "msdm_runner/run_record.hpp"

#include "msdm/wear_rate.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace msdm::runner {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("msdm_sweep_table_{}", name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A two-run load sweep; the first run finished with the summary below, the second did not run.
G65File two_load_sweep(const fs::path& dir) {
  write(dir / "case.toml", fmt::format(R"(problem = "g65"
materials = "{}/cases/materials.toml"
[lattice]
spacing_m = 100e-6
[specimen]
material = "D2"
nx = 41
ny = 21
[sand]
material = "silica_sand"
grain_sites = 3
grains = 2
[sweep]
load_N = [50.0, 100.0]
mass_scale = [1000.0]
)",
                                       MSDM_SOURCE_DIR));
  return read_g65_case((dir / "case.toml").string());
}

// A finished run of case 'c' as run_g65 records it: 12 sites worn, no energy wave speed, a rate
// without an interval, written before the estimator was named (no passes to estimate it from).
RunRecord finished_record(const G65Case& c) {
  RunRecord r;
  r.tool = "msdm run";
  r.version = "test";
  r.run = "test";
  r.inputs = nlohmann::json::object();
  r.calibration.sand = c.sand;
  r.specimen = c.specimen;
  r.lattice.spacing_m = 1e-4;
  r.lattice.thickness_m = c.lattice.t_m;
  r.wheel.speed_m_s = c.speed_m_s;
  r.time.dt_s = 1.25e-8;
  r.time.steps = 4000;
  r.diagnostics = {0.25, 300.0, std::nan("")}; // v/c not computed
  r.wear.worn_sites = 12;
  r.wear.worn_isolated_sites = 7;
  r.wear.volume_loss_mm3 = 0.012;
  r.wear.mean_sand_damage_pct = 44.5;
  r.wear.failed_matrix = 30;
  r.microstructure.particle_sites = 2;
  RateRecord& w = r.wear_rate.emplace();
  w.rate.rate_mm3_per_m = 0.5;
  w.rate.ci95_half_mm3_per_m = std::numeric_limits<double>::infinity();
  w.rate.u_stat_mm3_per_m = std::numeric_limits<double>::infinity();
  w.rate.u_run_in_mm3_per_m = std::nan("");
  w.rate.stationary = false;
  r.total_s = 1.5;
  return r;
}

void write_record(const fs::path& run_folder, const RunRecord& r) {
  write(run_folder / "summary.json", to_summary_json(r).dump());
}

TEST(SweepTable, ColumnsAreUniqueAndEverySweepKeyHasOne) {
  std::set<std::string_view> names;
  for (const SweepColumn& c : sweep_columns()) {
    EXPECT_TRUE(names.insert(c.name).second) << "column " << c.name << " twice";
    EXPECT_FALSE(c.meaning.empty()) << c.name;
  }
  for (const std::string& key : g65_sweep_key_names())
    EXPECT_TRUE(is_sweep_column(sweep_column_of_key(key))) << key;
  EXPECT_EQ(sweep_columns().front().name, "run");
  EXPECT_EQ(sweep_columns().back().name, "status");
}

TEST(SweepTable, WrittenAndReadBackCellByCell) {
  const fs::path dir = fresh_dir("round_trip");
  const G65File f = two_load_sweep(dir);
  ASSERT_EQ(f.runs.size(), 2u);
  write_record(dir / "out" / "runs" / f.runs[0].name, finished_record(f.runs[0].c));
  write_sweep_table(f, dir / "out");

  const std::string text = read(dir / "out" / "sweep.csv");
  const std::string header = text.substr(0, text.find('\n'));
  std::string expected;
  for (const SweepColumn& c : sweep_columns())
    expected += (expected.empty() ? "" : ",") + std::string(c.name);
  EXPECT_EQ(header, expected);

  const std::vector<SweepRow> rows = read_sweep_table(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  const SweepRow& done = rows[0];
  EXPECT_EQ(done.text("run"), f.runs[0].name);
  EXPECT_EQ(done.text("material"), "D2");
  EXPECT_DOUBLE_EQ(done.number("load_N"), 50.0);
  EXPECT_DOUBLE_EQ(done.number("mass_scale"), 1000.0);
  EXPECT_EQ(done.text("boundary"), "absorbing"); // the physical preset's default
  EXPECT_DOUBLE_EQ(done.number("refine"), 1.0);
  EXPECT_DOUBLE_EQ(done.number("dt_s"), 1.25e-8);
  EXPECT_DOUBLE_EQ(done.number("worn_sites"), 12.0);
  EXPECT_DOUBLE_EQ(done.number("volume_loss"), 0.012);
  EXPECT_DOUBLE_EQ(done.number("relative_loss"), 1.0); // the sweep's largest
  EXPECT_DOUBLE_EQ(done.number("ke_ie_ratio"), 0.25);
  EXPECT_EQ(done.text("speed_over_wave_speed"), ""); // null: not computed
  EXPECT_EQ(done.text("wear_rate_ci95_half"), "");
  EXPECT_EQ(done.text("wear_rate_u_stat"), "");
  EXPECT_EQ(done.text("wear_rate_stationary"), "0");
  EXPECT_EQ(done.text("wear_rate_u_run_in"), ""); // no passes to estimate it from
  EXPECT_DOUBLE_EQ(done.number("interface_strength_Pa"), -1.0);
  EXPECT_TRUE(done.finished());

  const SweepRow& not_run = rows[1];
  EXPECT_FALSE(not_run.finished());
  EXPECT_EQ(not_run.text("status"), "not run");
  EXPECT_DOUBLE_EQ(not_run.number("load_N"), 100.0); // from the case, known before the run
  EXPECT_EQ(not_run.text("volume_loss"), "");
  try {
    (void)not_run.number("volume_loss");
    ADD_FAILURE() << "an empty cell read as a number";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sweep.csv"), std::string::npos) << what;
    EXPECT_NE(what.find(f.runs[1].name), std::string::npos) << what;
    EXPECT_NE(what.find("volume_loss"), std::string::npos) << what;
  }
  // A column nobody declared is a programming error, found where it is asked for.
  EXPECT_THROW((void)done.text("volume_loss_mm3"), std::logic_error);
}

// One run's folder read on its own (the figures' movie run has no sweep.csv): the same cells
// as its row in the sweep's table, relative to itself.
TEST(SweepTable, OneRunsFolderReadsAsItsRow) {
  const fs::path dir = fresh_dir("one_run");
  const G65File f = two_load_sweep(dir);
  const fs::path run0 = dir / "out" / "runs" / f.runs[0].name;
  write_record(run0, finished_record(f.runs[0].c));
  write_sweep_table(f, dir / "out");
  const std::vector<SweepRow> rows = read_sweep_table(dir / "out" / "sweep.csv");
  const SweepRow one = read_run_row(f.runs[0], run0);
  for (const SweepColumn& c : sweep_columns())
    EXPECT_EQ(one.text(c.name), rows[0].text(c.name)) << c.name;
  EXPECT_DOUBLE_EQ(one.number("worn_sites"), 12.0);
  EXPECT_DOUBLE_EQ(one.number("mean_sand_damage_pct"), 44.5);
  const SweepRow missing = read_run_row(f.runs[1], dir / "out" / "runs" / f.runs[1].name);
  EXPECT_FALSE(missing.finished());
  EXPECT_EQ(missing.text("volume_loss"), "");
}

// The rate's standard uncertainty: summary.json's u_stat, or for a summary written before it
// was, the 95 % half-width over t(0.975, batches - 1) (here t(4) = 2.776445).
TEST(SweepTable, RateUncertaintyFromTheSummaryOrItsInterval) {
  const fs::path dir = fresh_dir("rate_u");
  const G65File f = two_load_sweep(dir);
  RunRecord r = finished_record(f.runs[0].c);
  r.wear_rate->rate.ci95_half_mm3_per_m = 0.1;
  r.wear_rate->rate.u_stat_mm3_per_m = 0.03;
  r.wear_rate->rate.batches = 5;
  r.wear_rate->rate.stationary = true;
  const nlohmann::json with = to_summary_json(r);
  nlohmann::json before = with;
  before["wear_rate"].erase("u_stat");
  write(dir / "out" / "runs" / f.runs[0].name / "summary.json", with.dump());
  write(dir / "out" / "runs" / f.runs[1].name / "summary.json", before.dump());
  write_sweep_table(f, dir / "out");
  const std::vector<SweepRow> rows = read_sweep_table(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].number("wear_rate_u_stat"), 0.03);
  EXPECT_NEAR(rows[1].number("wear_rate_u_stat"), 0.1 / 2.776445, 1e-6);
}

// The rate's columns: summary.json's when this build's estimator wrote them (its method), or
// for a summary from another rule (the run-in on the raw wear, or before the run-length check),
// the estimator again on its passes (the same loss and distance a run gives it: worn sites x
// site volume, steps x dt x speed).
TEST(SweepTable, RateColumnsFromTheSummaryOrItsPasses) {
  const fs::path dir = fresh_dir("run_in");
  const G65File f = two_load_sweep(dir);
  // 40 passes: the first 26 wear 10 sites, the rest 2, so the run-in outlasts half the run.
  const G65Case& c = f.runs[1].c;
  RunRecord r = finished_record(c);
  const double site_mm3 = c.lattice.l0_m * c.lattice.l0_m * c.lattice.t_m * 1e9;
  std::vector<double> loss, distance;
  for (int k = 0; k < 40; ++k) {
    const std::size_t worn = (k < 26 ? 10 : 2) + k % 3;
    r.passes.push_back({1000, worn, 0, 0, 0.0, 0.0, 0});
    loss.push_back(double(worn) * site_mm3);
    distance.push_back(1000 * 1.25e-8 * c.speed_m_s);
  }
  nlohmann::json before = to_summary_json(r);
  const WearRate expected = steady_wear_rate(loss, distance);
  ASSERT_FALSE(expected.run_in_settled);
  before["wear_rate"]["method"] = "MSER run-in, batch means (floor(sqrt(n)) batches), Student t "
                                  "95 %; run length: MSER over 3/4 of the run";
  nlohmann::json now = before;
  now["wear_rate"]["method"] = std::string(kWearRateMethod);
  now["wear_rate"]["run_in_settled"] = true;
  now["wear_rate"]["u_run_in"] = 0.0;
  now["wear_rate"]["stationary"] = true;
  write(dir / "out" / "runs" / f.runs[0].name / "summary.json", now.dump());
  write(dir / "out" / "runs" / f.runs[1].name / "summary.json", before.dump());
  write_sweep_table(f, dir / "out");
  const std::vector<SweepRow> rows = read_sweep_table(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].number("wear_rate_u_run_in"), 0.0); // what the summary says
  EXPECT_EQ(rows[0].text("wear_rate_stationary"), "1");
  EXPECT_EQ(rows[0].number("wear_rate"), 0.5);
  EXPECT_NEAR(rows[1].number("wear_rate"), expected.rate_mm3_per_m,
              1e-5 * expected.rate_mm3_per_m); // not the stored 0.5
  EXPECT_NEAR(rows[1].number("wear_rate_u_stat"), expected.u_stat_mm3_per_m,
              1e-5 * expected.u_stat_mm3_per_m);
  EXPECT_NEAR(rows[1].number("wear_rate_u_run_in"), expected.u_run_in_mm3_per_m,
              1e-5 * expected.u_run_in_mm3_per_m);
  EXPECT_GT(rows[1].number("wear_rate_u_run_in"), 0.0);
  EXPECT_EQ(rows[1].text("wear_rate_stationary"), "0");
}

// A suite's rows come from the runs' folders with their records: the same cells as the sweep.csv
// written beside them, and the record (passes included) for a finished run.
TEST(SweepTable, RowsFromTheFoldersCarryTheirRecords) {
  const fs::path dir = fresh_dir("records");
  const G65File f = two_load_sweep(dir);
  RunRecord r = finished_record(f.runs[0].c);
  r.passes.push_back({1000, 12, 7, 0, 44.5, 0.25, 30});
  write_record(dir / "out" / "runs" / f.runs[0].name, r);
  write_sweep_table(f, dir / "out");
  const std::vector<SweepRow> file = read_sweep_table(dir / "out" / "sweep.csv");
  const std::vector<SweepRow> rows = read_sweep_rows(f, dir / "out");
  ASSERT_EQ(rows.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const SweepColumn& c : sweep_columns())
      EXPECT_EQ(rows[i].text(c.name), file[i].text(c.name)) << i << " " << c.name;
  ASSERT_NE(rows[0].record(), nullptr);
  EXPECT_TRUE(rows[0].record()->passes == r.passes);
  EXPECT_EQ(rows[1].record(), nullptr); // not run
  EXPECT_EQ(file[0].record(), nullptr); // a row of a file has cells only
}

TEST(SweepTable, AnotherHeaderIsRefused) {
  const fs::path dir = fresh_dir("old_header");
  write(dir / "sweep.csv", "run,load_N,material,load_N,status\nx,1,D2,1,done\n");
  EXPECT_THROW(read_sweep_table(dir / "sweep.csv"), std::runtime_error);
  EXPECT_THROW(read_sweep_table(dir / "missing.csv"), std::runtime_error);
}

} // namespace
} // namespace msdm::runner
