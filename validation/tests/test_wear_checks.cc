// Rank statistics against hand-computed values, and the wear claims on synthetic sweep tables
// (a claim must hold where the data say so and fail where they do not).

#include "msdm/input_error.hpp"
#include "msdm_validation/rank_stats.hpp"
#include "msdm_validation/wear_suite.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>

namespace msdm::validation {
namespace {

TEST(RankStats, SpearmanAndKendall) {
  EXPECT_NEAR(spearman_rho({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0, 1e-12);
  EXPECT_NEAR(spearman_rho({1, 2, 3, 4}, {40, 30, 20, 10}), -1.0, 1e-12);
  // One adjacent swap among 4: rho = 1 - 6*2/(4*15) = 0.8; tau = (5 - 1)/6.
  EXPECT_NEAR(spearman_rho({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-12);
  EXPECT_NEAR(kendall_tau_b({1, 2, 3, 4}, {1, 3, 2, 4}), 4.0 / 6.0, 1e-12);
  // Ties: tau-b = (C - D)/sqrt((n0 - t_a)(n0 - t_b)) = (5 - 0)/sqrt(6 * 5).
  EXPECT_NEAR(kendall_tau_b({1, 2, 3, 4}, {1, 1, 2, 3}), 5.0 / std::sqrt(30.0), 1e-12);
}

TEST(RankStats, LineFitInteriorMaximumMonotone) {
  const LineFit f = fit_line({1, 2, 3, 4}, {3, 5, 7, 9});
  EXPECT_NEAR(f.slope, 2.0, 1e-12);
  EXPECT_NEAR(f.intercept, 1.0, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  EXPECT_EQ(interior_maximum({1, 3, 2}, 0.05), 1);
  EXPECT_EQ(interior_maximum({1, 2, 3}, 0.05), -1);
  EXPECT_EQ(interior_maximum({2.9, 3.0, 2.95}, 0.05), -1); // within the margin
  EXPECT_NEAR(monotone_fraction({1, 2, 1.5, 3}, +1), 2.0 / 3.0, 1e-12);
}

std::vector<SweepRow> table(const std::vector<std::string>& materials,
                            const std::vector<double>& loads,
                            double (*wear)(std::size_t material, double load)) {
  std::vector<SweepRow> rows;
  for (std::size_t m = 0; m < materials.size(); ++m)
    for (double L : loads)
      rows.push_back({{"run", fmt::format("{}_{}", materials[m], L)},
                      {"material", materials[m]},
                      {"load_N", fmt::format("{}", L)},
                      {"hardness_HRC", fmt::format("{}", 20.0 * double(m + 1))},
                      {"volume_loss", fmt::format("{:.17g}", wear(m, L))},
                      {"mean_sand_damage_pct", fmt::format("{:.17g}", double(m + 1) * L / 10)},
                      {"status", "done"}});
  return rows;
}

TEST(WearChecks, RankingLinearAndMaximum) {
  const std::vector<std::string> mats{"A", "B", "C"};
  const auto rows = table(mats, {25, 50, 75, 100}, [](std::size_t m, double L) {
    return (3.0 - double(m)) * L; // A > B > C, linear
  });
  WearClaimSpec rank{"r", "s", "ranking", "load_N", mats};
  EXPECT_TRUE(check_claim(rank, rows, "volume_loss").holds);
  WearClaimSpec reversed{"r", "s", "ranking", "load_N", {"C", "B", "A"}};
  const ClaimOutcome o = check_claim(reversed, rows, "volume_loss");
  EXPECT_FALSE(o.holds);
  EXPECT_NEAR(o.metrics.at("spearman_pooled"), -1.0, 1e-12);
  WearClaimSpec lin{"l", "s", "linear", "load_N", mats};
  EXPECT_TRUE(check_claim(lin, rows, "volume_loss").holds);
  WearClaimSpec rises{"u", "s", "rises", "load_N", mats};
  EXPECT_TRUE(check_claim(rises, rows, "volume_loss").holds);
  WearClaimSpec max{"m", "s", "interior_max", "load_N", {"A"}, 0.05};
  EXPECT_FALSE(check_claim(max, rows, "volume_loss").holds);
  const auto peaked = table(mats, {25, 50, 75, 100}, [](std::size_t, double L) {
    return 100.0 - (L - 60) * (L - 60) / 100; // maximum near 60
  });
  EXPECT_TRUE(check_claim(max, peaked, "volume_loss").holds);
  WearClaimSpec flat{"f", "s", "flat", "load_N", {"A"}, 0.1};
  EXPECT_FALSE(check_claim(flat, rows, "volume_loss").holds);
  // Sand damage grows with the hardness index and with load in this table.
  WearClaimSpec sand{"h", "s", "sand_hardness", "load_N", mats};
  EXPECT_TRUE(check_claim(sand, rows, "volume_loss").holds);
}

// Nothing wore anywhere: a ranking or a trend of zeros is untestable, not "does not hold"; one
// run that wore makes the claim testable again (and then it fails here).
TEST(WearChecks, AllZeroWearIsUntestable) {
  const std::vector<std::string> mats{"A", "B"};
  const auto zeros = table(mats, {1, 2, 3}, [](std::size_t, double) { return 0.0; });
  for (const char* check : {"ranking", "linear", "rises"}) {
    const ClaimOutcome o = check_claim({"c", "s", check, "load_N", mats}, zeros, "volume_loss");
    EXPECT_EQ(o.verdict, Verdict::untestable) << check;
    EXPECT_FALSE(o.holds) << check;
    EXPECT_NE(o.detail.find("nothing wore"), std::string::npos) << o.detail;
  }
  const auto one =
      table(mats, {1, 2, 3}, [](std::size_t m, double L) { return m == 1 && L == 3 ? 1.0 : 0.0; });
  const ClaimOutcome o = check_claim({"c", "s", "ranking", "load_N", mats}, one, "volume_loss");
  EXPECT_EQ(o.verdict, Verdict::does_not_hold);
  EXPECT_EQ(std::string(verdict_name(o.verdict)), "does not hold");
  const auto ordered =
      table(mats, {1, 2, 3}, [](std::size_t m, double L) { return (2.0 - double(m)) * L; });
  EXPECT_EQ(check_claim({"c", "s", "ranking", "load_N", mats}, ordered, "volume_loss").verdict,
            Verdict::holds);
}

TEST(WearChecks, UnfinishedRunIsAnError) {
  auto rows = table({"A", "B"}, {1, 2}, [](std::size_t, double L) { return L; });
  rows[1].set_text("status", "not run");
  WearClaimSpec rank{"r", "s", "ranking", "load_N", {"A", "B"}};
  EXPECT_THROW(check_claim(rank, rows, "volume_loss"), std::runtime_error);
}

// Repeated runs (seeds) at one value are averaged; a series may be told apart by a column
// other than the material; 'monotone' asks every step of the means to go the claimed way.
TEST(WearChecks, MeansOverSeedsSeriesColumnAndMonotone) {
  std::vector<SweepRow> rows;
  // Two series by fraction: "0" (plain) wears 10 L, "0.2" wears 6 L; seeds scatter +-1.
  // Fraction 0.2 at load 2 has means 12 +- 1, between its neighbours 6 and 18.
  for (const char* fr : {"0", "0.2"})
    for (double L : {1.0, 2.0, 3.0})
      for (int seed = 0; seed < 3; ++seed) {
        const double base = (std::string(fr) == "0" ? 10.0 : 6.0) * L;
        rows.push_back({{"run", fmt::format("{}_{}_{}", fr, L, seed)},
                        {"material", "Al_matrix"},
                        {"fraction_asked", fr},
                        {"load_N", fmt::format("{}", L)},
                        {"hardness_HRC", "0"},
                        {"volume_loss", fmt::format("{:.17g}", base + double(seed - 1))},
                        {"status", "done"}});
      }
  WearClaimSpec below{"b", "s", "ranking", "load_N", {"0", "0.2"}};
  below.series = "fraction_asked";
  ClaimOutcome o = check_claim(below, rows, "volume_loss");
  EXPECT_TRUE(o.holds) << o.detail;
  WearClaimSpec linear{"l", "s", "linear", "load_N", {"0.2"}};
  linear.series = "fraction_asked";
  o = check_claim(linear, rows, "volume_loss");
  EXPECT_TRUE(o.holds) << o.detail;
  EXPECT_NEAR(o.metrics.at("r2_min"), 1.0, 1e-12); // the means lie on 6 L exactly
  // Two loads only: a line always fits, so linearity is not shown.
  std::vector<SweepRow> two;
  for (const SweepRow& r : rows)
    if (r.text("load_N") != "3")
      two.push_back(r);
  EXPECT_FALSE(check_claim(linear, two, "volume_loss").holds);
  // The spread is shown: sd of {5, 6, 7} is 1.
  WearClaimSpec rises{"r", "s", "rises", "load_N", {"0.2"}};
  rises.series = "fraction_asked";
  rises.monotone = true;
  o = check_claim(rises, rows, "volume_loss");
  EXPECT_TRUE(o.holds) << o.detail;
  EXPECT_NE(o.detail.find("6+-1"), std::string::npos) << o.detail;
  EXPECT_NE(o.detail.find("mean+-sd of 3"), std::string::npos) << o.detail;
  // One mean out of step: the trend still rises, a monotone claim does not hold.
  for (SweepRow& r : rows)
    if (r.text("fraction_asked") == "0.2" && r.text("load_N") == "2")
      r.set_number("volume_loss", r.number("volume_loss") + 8.0); // 20 > 18
  o = check_claim(rises, rows, "volume_loss");
  EXPECT_FALSE(o.holds) << o.detail;
  rises.monotone = false;
  EXPECT_TRUE(check_claim(rises, rows, "volume_loss").holds);
}

// Steady-state rates judged with each run's own standard uncertainty (measure = "wear_rate",
// column wear_rate_u_stat): one run per point is enough for a finite u_stat, replicates' scatter
// can only add to it, and a run without an interval leaves its point unresolved.
std::vector<SweepRow> rate_table(const std::vector<double>& rate_A,
                                 const std::vector<double>& rate_B, const std::string& u_stat) {
  std::vector<SweepRow> rows;
  const std::vector<double> loads{50, 100};
  for (std::size_t i = 0; i < loads.size(); ++i)
    for (const auto& [m, r] : {std::pair{"A", rate_A[i]}, std::pair{"B", rate_B[i]}})
      rows.push_back({{"run", fmt::format("{}_{}", m, loads[i])},
                      {"material", m},
                      {"load_N", fmt::format("{}", loads[i])},
                      {"wear_rate", fmt::format("{:.17g}", r)},
                      {"wear_rate_u_stat", u_stat},
                      {"wear_rate_stationary", "1"},
                      {"status", "done"}});
  return rows;
}

TEST(WearChecks, RatesCarryTheirRunsIntervals) {
  const WearClaimSpec rank{"r", "s", "ranking", "load_N", {"A", "B"}};
  const auto narrow = rate_table({2.0, 2.2}, {1.0, 1.1}, "0.1");
  const auto s = uncertain_series(rank, {&narrow}, nullptr, "wear_rate", "wear_rate_u_stat");
  ASSERT_EQ(s.at("A").size(), 2u);
  EXPECT_NEAR(s.at("A")[0].value, 2.0, 1e-15);
  EXPECT_NEAR(s.at("A")[0].u_stat, 0.1, 1e-12);
  EXPECT_EQ(s.at("A")[0].u_num, 0.0);
  // Without the interval column a single run has no scatter estimate.
  EXPECT_TRUE(
      std::isinf(uncertain_series(rank, {&narrow}, nullptr, "wear_rate").at("A")[0].u_stat));

  ClaimOutcome o;
  judge_with_uncertainty(rank, s, {50, 100}, o);
  EXPECT_EQ(o.verdict_u, Verdict::holds) << o.detail_u;
  // The same means inside wide intervals: unresolved, not "holds" and not "does not hold".
  const auto wide = rate_table({2.0, 2.2}, {1.0, 1.1}, "1.53");
  judge_with_uncertainty(rank,
                         uncertain_series(rank, {&wide}, nullptr, "wear_rate", "wear_rate_u_stat"),
                         {50, 100}, o);
  EXPECT_EQ(o.verdict_u, Verdict::unresolved) << o.detail_u;
  // The claimed order reversed beyond the intervals: does not hold.
  const auto reversed = rate_table({1.0, 1.1}, {2.0, 2.2}, "0.1");
  judge_with_uncertainty(
      rank, uncertain_series(rank, {&reversed}, nullptr, "wear_rate", "wear_rate_u_stat"),
      {50, 100}, o);
  EXPECT_EQ(o.verdict_u, Verdict::does_not_hold) << o.detail_u;
  // A run too short for an interval: its point's u_stat is infinite.
  const auto none = rate_table({2.0, 2.2}, {1.0, 1.1}, "");
  EXPECT_TRUE(std::isinf(
      uncertain_series(rank, {&none}, nullptr, "wear_rate", "wear_rate_u_stat").at("B")[1].u_stat));

  // Two replicates: the mean, and the larger of the replicates' standard error (here
  // |2.0 - 3.0| / 2 = 0.5) and the runs' own uncertainty of the mean (0.1 / sqrt(2)).
  const auto other = rate_table({3.0, 2.2}, {1.0, 1.1}, "0.1");
  const auto two =
      uncertain_series(rank, {&narrow, &other}, nullptr, "wear_rate", "wear_rate_u_stat");
  EXPECT_NEAR(two.at("A")[0].value, 2.5, 1e-15);
  EXPECT_NEAR(two.at("A")[0].u_stat, 0.5, 1e-12);
  EXPECT_NEAR(two.at("A")[1].u_stat, 0.1 / std::sqrt(2.0), 1e-12); // replicates agree exactly

  // The mass scale's share of u_num is relative to the value, in quadrature with the dt
  // variant's change (here 2.0 -> 2.3 at 50 N).
  const auto ms = uncertain_series(rank, {&narrow}, nullptr, "wear_rate", "wear_rate_u_stat", 0.1);
  EXPECT_NEAR(ms.at("A")[0].u_num, 0.2, 1e-12);
  EXPECT_NEAR(ms.at("B")[1].u_num, 0.11, 1e-12);
  const auto dt = rate_table({2.3, 2.2}, {1.0, 1.1}, "0.1");
  EXPECT_NEAR(
      uncertain_series(rank, {&narrow}, &dt, "wear_rate", "wear_rate_u_stat", 0.1).at("A")[0].u_num,
      std::hypot(0.3, 0.2), 1e-12);

  // A run-in that outlasted half the run: its u_run_in joins u_num in quadrature, the mean over
  // replicates (a bias of one sign does not average down); an empty cell counts as 0.
  auto unsettled = narrow;
  unsettled[0].set_text("wear_rate_u_run_in", "0.4"); // A at 50 N
  auto unsettled_too = narrow;
  unsettled_too[0].set_text("wear_rate_u_run_in", "0.2");
  const auto run_in = uncertain_series(rank, {&unsettled, &unsettled_too}, nullptr, "wear_rate",
                                       "wear_rate_u_stat", 0.1, "wear_rate_u_run_in");
  EXPECT_NEAR(run_in.at("A")[0].u_num, std::hypot(0.2, 0.3), 1e-12);
  EXPECT_NEAR(run_in.at("B")[1].u_num, 0.11, 1e-12);
}

// Sand damage with uncertainty: the materials' means must rank by hardness (harder, more damage)
// and every series rise along the swept value, each at 95 %.
TEST(WearChecks, SandHardnessJudgedWithUncertainty) {
  const WearClaimSpec sand{"s", "w", "sand_hardness", "load_N", {"soft", "hard"}};
  // Each material at 50 and 100 N with one uncertainty; hardness in {soft, hard} order.
  auto judge = [&](std::vector<double> soft, std::vector<double> hard, double u,
                   std::vector<double> hrc) {
    std::map<std::string, std::vector<Uncertain>> s;
    for (std::size_t i = 0; i < 2; ++i) {
      s["soft"].push_back({soft[i], 0, u});
      s["hard"].push_back({hard[i], 0, u});
    }
    ClaimOutcome o;
    judge_with_uncertainty(sand, s, {50, 100}, o, hrc);
    return o;
  };
  ClaimOutcome o = judge({10, 20}, {40, 60}, 1, {20, 60});
  EXPECT_EQ(o.verdict_u, Verdict::holds) << o.detail_u;
  // Hardness the other way round: the order is refuted.
  o = judge({10, 20}, {40, 60}, 1, {60, 20});
  EXPECT_EQ(o.verdict_u, Verdict::does_not_hold) << o.detail_u;
  // Ordered, but the hard series falls with load beyond its uncertainty: does not hold.
  o = judge({10, 20}, {60, 40}, 1, {20, 60});
  EXPECT_EQ(o.verdict_u, Verdict::does_not_hold) << o.detail_u;
  // Inside wide uncertainty: unresolved.
  o = judge({10, 12}, {14, 16}, 20, {20, 60});
  EXPECT_EQ(o.verdict_u, Verdict::unresolved) << o.detail_u;
  // Equal hardness: nothing to rank.
  o = judge({10, 20}, {40, 60}, 1, {30, 30});
  EXPECT_EQ(o.verdict_u, Verdict::untestable) << o.detail_u;
}

// The shipped final-numerics suite reads as wear_rate; an unknown measure is refused by name.
TEST(WearChecks, SuiteMeasureIsReadAndChecked) {
  const std::string src = MSDM_SOURCE_DIR;
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_final.toml").measure, "wear_rate");
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_ci.toml").measure, "volume_loss");
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_final.toml").u_num_mass_scale, 0.14);
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_ci.toml").u_num_mass_scale, 1.0);
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_final.toml").u_num_domain, 0.12);
  EXPECT_EQ(read_wear_suite(src + "/validation/wear_suite_ci.toml").u_num_relative(), 1.0);
  // The shares combine as a root sum of squares.
  WearSuiteSpec both;
  both.u_num_mass_scale = 0.6;
  both.u_num_domain = 0.8;
  EXPECT_DOUBLE_EQ(both.u_num_relative(), 1.0);
  both.u_num_mass_scale = 0.2;
  both.u_num_domain = 0.4;
  both.u_num_dt = 0.4;
  EXPECT_DOUBLE_EQ(both.u_num_relative(), 0.6);
  // A suite whose first line is 'line' is refused with an error naming each of 'names'.
  auto expect_refused = [&](const std::string& line, const std::vector<std::string>& names) {
    const std::filesystem::path bad =
        std::filesystem::temp_directory_path() / "msdm_suite_bad_key.toml";
    std::ofstream(bad) << line << "\n[[sweep]]\nname = \"s\"\ncase = \"" << src
                       << "/cases/g65/ch5_loads.toml\"\n";
    try {
      read_wear_suite(bad.string());
      ADD_FAILURE() << line << " was accepted";
    } catch (const InputError& e) {
      for (const std::string& n : names)
        EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
    std::filesystem::remove(bad);
  };
  expect_refused("measure = \"wear_depth\"", {"measure", "wear_rate"});
  // A mass-scale share outside [0, 1]: the key, the value and the range.
  expect_refused("u_num_mass_scale = 1.5", {"u_num_mass_scale", "1.5"});
  expect_refused("u_num_domain = -0.1", {"u_num_domain", "-0.1"});
  expect_refused("u_num_dt = 1.2", {"u_num_dt", "1.2"});
}

// The entry variant ([robustness] entry_spread_spacings): a claim holds or does not hold with
// uncertainty only when it does so under both entries; the spread is read and refused, before
// any run, where a grain started in it would have no path left on some run's specimen.
TEST(WearChecks, EntryVariantIsJudgedUnderBothEntriesAndItsSpreadChecked) {
  EXPECT_EQ(entry_verdict(Verdict::holds, Verdict::holds), Verdict::holds);
  EXPECT_EQ(entry_verdict(Verdict::does_not_hold, Verdict::does_not_hold), Verdict::does_not_hold);
  EXPECT_EQ(entry_verdict(Verdict::holds, Verdict::does_not_hold), Verdict::unresolved);
  EXPECT_EQ(entry_verdict(Verdict::does_not_hold, Verdict::holds), Verdict::unresolved);
  EXPECT_EQ(entry_verdict(Verdict::holds, Verdict::unresolved), Verdict::unresolved);
  EXPECT_EQ(entry_verdict(Verdict::unresolved, Verdict::holds), Verdict::unresolved);
  EXPECT_EQ(entry_verdict(Verdict::holds, Verdict::untestable), Verdict::unresolved);
  EXPECT_EQ(entry_verdict(Verdict::untestable, Verdict::untestable), Verdict::untestable);

  const std::string src = MSDM_SOURCE_DIR;
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "msdm_suite_entry.toml";
  // ch5_loads.toml: 109 sites wide, 3-site grains, so a spread must stay below 103.
  auto suite = [&](const std::string& robustness) {
    std::ofstream(file) << "[[sweep]]\nname = \"loads\"\ncase = \"" << src
                        << "/cases/g65/ch5_loads.toml\"\n\n[[claim]]\nid = \"rank\"\n"
                        << "sweep = \"loads\"\ncheck = \"ranking\"\nrobustness = true\n"
                        << "materials = [\"Al6061\", \"D2\"]\n\n[robustness]\n"
                        << robustness << "\n";
    return file.string();
  };
  EXPECT_EQ(read_wear_suite(suite("seeds = [2]")).robustness_entry_spread, 0.0);
  EXPECT_EQ(read_wear_suite(suite("entry_spread_spacings = 40")).robustness_entry_spread, 40.0);
  EXPECT_EQ(read_wear_suite(suite("entry_spread_spacings = 102.5")).robustness_entry_spread, 102.5);
  for (const std::string bad : {"103", "-1"}) {
    try {
      read_wear_suite(suite("entry_spread_spacings = " + bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("msdm_suite_entry.toml"), std::string::npos) << what;
      EXPECT_NE(what.find("entry_spread_spacings"), std::string::npos) << what;
      EXPECT_NE(what.find(bad), std::string::npos) << what;
      if (bad == "103") {
        EXPECT_NE(what.find("\"loads\""), std::string::npos) << what;
      }
    }
  }
  std::filesystem::remove(file);
}

} // namespace
} // namespace msdm::validation
