// summary.json of a rubber-wheel run holds exactly the declared keys
// (runner/src/summary_schema.cpp) with their declared types, for both presets; and the check finds
// what is wrong with a file that is not as declared.
#include "msdm/case_spec.hpp"
#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/run_pressed_sand.hpp"
#include "msdm_runner/summary_schema.hpp"

#include "fresh_run.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace msdm::runner {
namespace {

namespace fs = std::filesystem;

// Runs 'case_text' (materials path filled in) in a fresh folder and returns its summary.json.
nlohmann::json run_summary(const std::string& name, const std::string& case_text) {
  std::ifstream in(test::run_case_text("summary_schema_" + name, case_text) / "summary.json");
  std::ostringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& line : v)
    s += line + "\n";
  return s;
}

const char* kThesisCase = R"(problem = "g65"
preset = "thesis"
materials = "{materials}"
[specimen]
material = "HR_steel"
nx = 60
ny = 20
[wheel]
relative_load = 0.25
)";

TEST(SummarySchema, PhysicalRunWritesTheDeclaredKeys) {
  const nlohmann::json s = run_summary("physical", test::kSmallPhysicalCase);
  EXPECT_EQ(joined(check_summary_keys(s, Preset::physical)), "");
}

// The shipped pressed-sand case: its summary.json against pressed_sand_summary_keys().
TEST(SummarySchema, PressedSandRunWritesTheDeclaredKeys) {
  const fs::path out = fs::temp_directory_path() / "msdm_summary_schema_pressed_sand";
  fs::remove_all(out);
  RunOptions opt;
  opt.out = out;
  opt.quiet = true;
  ASSERT_EQ(
      run_pressed_sand(read_case(MSDM_SOURCE_DIR "/cases/pressed_sand.toml").pressed_sand, opt), 0);
  std::ifstream in(out / "summary.json");
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json s = nlohmann::json::parse(text.str());
  EXPECT_EQ(joined(check_summary_keys(s, pressed_sand_summary_keys(), Preset::physical)), "");
  // And it is not a rubber-wheel summary: the g65 declaration finds what differs.
  EXPECT_NE(joined(check_summary_keys(s, Preset::physical)), "");
}

// The thesis-code replica (one literal run at relative load 1) against its own declaration.
TEST(SummarySchema, ThesisCodeReplicaWritesTheDeclaredKeys) {
  const nlohmann::json s = run_summary("thesis_code", R"(problem = "g65"
preset = "thesis_code"
materials = "{materials}"
[specimen]
material = "Cu110"
[wheel]
relative_load = 1.0
)");
  EXPECT_EQ(joined(check_summary_keys(s, thesis_code_summary_keys(), Preset::thesis_code)), "");
}

TEST(SummarySchema, ThesisPresetRunWritesTheDeclaredKeys) {
  const nlohmann::json s = run_summary("thesis", kThesisCase);
  EXPECT_EQ(joined(check_summary_keys(s, Preset::thesis)), "");
}

TEST(SummarySchema, FindsUndeclaredMissingAndMistypedKeys) {
  nlohmann::json s = run_summary("physical_edit", test::kSmallPhysicalCase);
  ASSERT_TRUE(check_summary_keys(s, Preset::physical).empty());
  nlohmann::json extra = s, missing = s, mistyped = s, in_array = s;
  extra["wheel"]["slip"] = 0.1;
  missing["wear"].erase("worn_sites");
  mistyped["time"]["steps"] = "many";
  in_array["passes"][1]["grain_id"] = 2;
  auto first = [](const nlohmann::json& j, Preset p) {
    const std::vector<std::string> v = check_summary_keys(j, p);
    return v.empty() ? std::string() : v.front();
  };
  EXPECT_EQ(first(extra, Preset::physical), "wheel.slip: not declared");
  EXPECT_EQ(first(missing, Preset::physical), "wear.worn_sites: declared but not written");
  EXPECT_EQ(first(mistyped, Preset::physical), "time.steps: is string, declared integer");
  EXPECT_EQ(first(in_array, Preset::physical), "passes[].grain_id: not declared");
  // A physical run's calibration read as a thesis-preset one.
  const std::string wrong = joined(check_summary_keys(s, Preset::thesis));
  EXPECT_NE(wrong.find("calibration.load_sharing: declared for physical runs only"),
            std::string::npos)
      << wrong;
  EXPECT_NE(wrong.find("calibration.units: declared but not written"), std::string::npos) << wrong;
}

// A rows-of-numbers key (e.g. ladder.json's wear[material][load]) accepts only arrays of number
// arrays.
TEST(SummarySchema, RowsOfNumbersAreTyped) {
  using namespace json_types;
  const std::vector<JsonKey> keys = {{"wear", kNumberRows, "", "rows"}};
  auto problems = [&](const char* text) {
    return check_summary_keys(nlohmann::json::parse(text), keys, Preset::physical);
  };
  EXPECT_TRUE(problems(R"({"wear": [[0, 1.5], [2, 3]]})").empty());
  EXPECT_TRUE(problems(R"({"wear": []})").empty());
  EXPECT_EQ(joined(problems(R"({"wear": [[0, "x"]]})")),
            "wear: is array, declared arrays of numbers\n");
  EXPECT_FALSE(problems(R"({"wear": [1, 2]})").empty());
}

// An optional key may be absent, and its children with it; when present, its children are
// checked like any key.
TEST(SummarySchema, OptionalKeysMayBeAbsentButNotHalfWritten) {
  using namespace json_types;
  const std::vector<JsonKey> keys = {{"seconds", kNumber, "s", "time"},
                                     {"study", kObject, "", "a study", KeyScope::optional},
                                     {"study.order", kNumber, "", "its order"},
                                     {"study.levels", kObjects, "", "levels"},
                                     {"study.levels[].h", kNumber, "m", "spacing"}};
  auto problems = [&](const char* text) {
    return joined(check_summary_keys(nlohmann::json::parse(text), keys, Preset::physical));
  };
  EXPECT_EQ(problems(R"({"seconds": 1})"), "");
  EXPECT_EQ(problems(R"({"seconds": 1, "study": {"order": 2, "levels": [{"h": 1e-5}]}})"), "");
  EXPECT_EQ(problems(R"({"seconds": 1, "study": {"levels": [{"h": 1e-5}]}})"),
            "study.order: declared but not written\n");
  EXPECT_EQ(problems(R"({"study": {"order": 2, "levels": []}})"),
            "seconds: declared but not written\n");
}

} // namespace
} // namespace msdm::runner
