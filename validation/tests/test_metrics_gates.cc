// Field metrics, convergence order, GCI and gates on hand-computed inputs.

#include "msdm/input_error.hpp"
#include "msdm_validation/field_metrics.hpp"
#include "msdm_validation/gates.hpp"
#include "msdm_validation/grain_frame.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace msdm::validation {
namespace {

TEST(FieldMetrics, HandComputedValues) {
  const std::vector<double> b{-2, -1, 1, 2}, a{-2, -1, 1, 3};
  const std::vector<Point2> at{{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  const FieldMetrics m = compare_fields(a, b, at, {true, true, true, true});
  EXPECT_NEAR(m.rel_l2, 1.0 / std::sqrt(10.0), 1e-15);
  EXPECT_DOUBLE_EQ(m.max_abs_error, 1.0);
  EXPECT_DOUBLE_EQ(m.max_error_at.x, 3.0);
  EXPECT_DOUBLE_EQ(m.sign_agreement, 1.0);
  EXPECT_DOUBLE_EQ(m.min_distance_m, 0.0);
  EXPECT_GT(m.pearson_r, 0.98);
  // A mask, and a sign that disagrees.
  const FieldMetrics w =
      compare_fields({1, -1, 5}, {1, 1, 5}, {{0, 0}, {1, 0}, {9, 9}}, {true, true, false});
  EXPECT_EQ(w.points, 2u);
  EXPECT_DOUBLE_EQ(w.sign_agreement, 0.5);
  EXPECT_NEAR(w.rel_l2, 2 / std::sqrt(2.0), 1e-15);
}

TEST(FieldMetrics, MirrorTwinMinimaPickTheSameSide) {
  // Both fields have two equal minima at x = -1 and x = +1; both must pick x = +1.
  const std::vector<Point2> at{{-1, 0}, {0, 0}, {1, 0}};
  const FieldMetrics m = compare_fields({-3, 0, -3}, {-2, 1, -2 + 1e-14}, at, {true, true, true});
  EXPECT_DOUBLE_EQ(m.min_a_at.x, 1.0);
  EXPECT_DOUBLE_EQ(m.min_b_at.x, 1.0);
  EXPECT_DOUBLE_EQ(m.min_distance_m, 0.0);
}

// A field that moves with the load comes back unchanged wherever every sample reaches; a part
// that alternates in sign from sample to sample (ringing not locked to the load) averages to
// its mean over the samples.
TEST(GrainFrameAverage, KeepsWhatMovesWithTheLoadAndAveragesTheRest) {
  const int nx = 21, ny = 4, K = 3;
  auto moving = [&](int i, int j) { return std::exp(-0.1 * (i - 10) * (i - 10)) / (1.0 + j); };
  GrainFrameAverage locked(nx, ny), ringing(nx, ny);
  for (int k = -K; k <= K; ++k) {
    std::vector<double> f(std::size_t(nx * ny)), g(f.size());
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        f[std::size_t(j * nx + i)] = moving(i - k, j); // the load k columns along
        g[std::size_t(j * nx + i)] = moving(i - k, j) + (k % 2 == 0 ? 1.0 : -1.0);
      }
    locked.add(f, k);
    ringing.add(g, k);
  }
  EXPECT_EQ(locked.samples(), 2 * K + 1);
  const std::vector<double> a = locked.mean(), b = ringing.mean();
  for (int j = 0; j < ny; ++j)
    for (int i = K; i < nx - K; ++i) { // every sample reaches these
      EXPECT_NEAR(a[std::size_t(j * nx + i)], moving(i, j), 1e-15);
      // Three samples of +1 (k even) and four of -1: the ringing's mean, -1/7.
      EXPECT_NEAR(b[std::size_t(j * nx + i)], moving(i, j) - 1.0 / 7.0, 1e-14);
    }
  EXPECT_THROW(locked.add(std::vector<double>(3), 0), std::logic_error);
}

TEST(Convergence, ObservedOrderAndGciOfASyntheticSequence) {
  // e = C h^p with p = 1.5.
  const std::vector<double> h{1, 0.5, 0.25};
  std::vector<double> e;
  for (double x : h)
    e.push_back(0.3 * std::pow(x, 1.5));
  EXPECT_NEAR(observed_order(h, e), 1.5, 1e-12);
  // f = f* + C h^p on grids 1 (fine), 2, 3 with ratio 2: GCI recovers p and f*.
  const double fs = 2.0;
  const Gci g = grid_convergence_index(fs + 0.1 * std::pow(0.25, 2), fs + 0.1 * std::pow(0.5, 2),
                                       fs + 0.1 * std::pow(1.0, 2), 2.0);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.order, 2.0, 1e-12);
  EXPECT_NEAR(g.extrapolated, fs, 1e-12);
  EXPECT_NEAR(g.gci_fine, 1.25 * std::abs(0.1 * (0.25 - 0.0625) / (fs + 0.1 * 0.0625)) / 3, 1e-12);
  EXPECT_FALSE(grid_convergence_index(1.0, 1.1, 1.0, 2.0).valid); // oscillating
}

class Gates : public ::testing::Test {
protected:
  std::filesystem::path file = std::filesystem::temp_directory_path() / "msdm_gates_test.toml";
  void write(const std::string& text) { std::ofstream(file) << text; }
  void TearDown() override { std::filesystem::remove(file); }
};

TEST_F(Gates, RegressionGoalAndMissingMetrics) {
  write(R"([[gate]]
name = "reg"
metric = "a"
kind = "regression"
better = "lower"
baseline = 0.1
tolerance = 0.01
why = "test"
[[gate]]
name = "goal"
metric = "b"
kind = "goal"
better = "higher"
threshold = 0.9
why = "test"
[[gate]]
name = "absent"
metric = "c"
kind = "goal"
better = "higher"
threshold = 0.9
why = "test"
)");
  const auto gates = read_gates(file.string());
  ASSERT_EQ(gates.size(), 3u);
  auto r = evaluate_gates(gates, {{"a", 0.105}, {"b", 0.95}});
  EXPECT_EQ(r[0].status, GateStatus::pass);
  EXPECT_EQ(r[1].status, GateStatus::pass);
  EXPECT_EQ(r[2].status, GateStatus::missing);
  r = evaluate_gates(gates, {{"a", 0.111}, {"b", 0.85}, {"c", 1.0}});
  EXPECT_EQ(r[0].status, GateStatus::fail);
  EXPECT_EQ(r[1].status, GateStatus::goal_not_met);
  EXPECT_NE(r[1].message.find("0.85"), std::string::npos);
  EXPECT_EQ(r[2].status, GateStatus::pass);
  // A goal is met on its threshold: "holds >= 1" on a 0/1 metric is reachable.
  r = evaluate_gates(gates, {{"a", 0.1}, {"b", 0.9}, {"c", 0.9}});
  EXPECT_EQ(r[1].status, GateStatus::pass);
  EXPECT_EQ(r[2].status, GateStatus::pass);
}

TEST_F(Gates, BadGateFilesAreRefused) {
  write(
      "[[gate]]\nname = \"x\"\nmetric = \"a\"\nkind = \"hope\"\nbetter = \"lower\"\nwhy = \"\"\n");
  EXPECT_THROW(read_gates(file.string()), InputError);
  write("[[gate]]\nname = \"x\"\nmetric = \"a\"\nkind = \"goal\"\nbetter = \"lower\"\n"
        "threshold = 1\nbaseline = 2\nwhy = \"\"\n");
  try {
    read_gates(file.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a goal gate has a threshold"), std::string::npos);
  }
  write("[[gate]]\nname = \"x\"\nmetric = \"a\"\nkind = \"goal\"\nbetter = \"lower\"\n"
        "threshold = 1\nwhy = \"\"\ncolour = 3\n");
  EXPECT_THROW(read_gates(file.string()), InputError);
}

} // namespace
} // namespace msdm::validation
