// Malformed case files and material tables: each must be refused with a message that names
// the file, the line, the key, the value and what would have been allowed.

#include "msdm/case_spec.hpp"
#include "msdm/input_error.hpp"
#include "msdm/pressed_sand.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>

namespace msdm {
namespace {

namespace fs = std::filesystem;

const char* kGoodCase = R"(problem = "pressed_sand"
[lattice]
stencil = "moore"
spacing_m = 10e-6
[block]
material = "Al6061"
nx = 20
ny = 10
[grain]
material = "silica_sand"
n = 4
force_N = 0.01
)";

class CaseErrors : public ::testing::Test {
protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("msdm_case_errors_" +
           std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir);
    fs::copy_file(fs::path(MSDM_SOURCE_DIR) / "cases" / "materials.toml", dir / "materials.toml",
                  fs::copy_options::overwrite_existing);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  // Replaces the first line matching 'from' in the good case (or appends 'to').
  std::string variant(const std::string& from, const std::string& to) {
    std::string s = kGoodCase;
    if (from.empty())
      return s + to + "\n";
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
  }
  // Reads (and builds) the case and returns the error message; fails if it is accepted.
  std::string error_of(const std::string& text) {
    const std::string path = write("case.toml", text);
    try {
      CaseFile cf = read_case(path);
      build_pressed_sand(cf.pressed_sand);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return {};
  }
};

TEST_F(CaseErrors, GoodCaseIsAccepted) {
  const CaseFile cf = read_case(write("case.toml", kGoodCase));
  EXPECT_EQ(cf.pressed_sand.nx, 20);
  EXPECT_EQ(cf.pressed_sand.grain_n, 4);
  EXPECT_DOUBLE_EQ(cf.pressed_sand.lattice.t_m, 10e-6);
}

// Values inside the table's ranges whose derived stable step is zero or not finite: refused as
// input (exit 2 in the tool) naming the material, not run to a NaN "converged" state.
TEST_F(CaseErrors, ExtremeMaterialGivesNoStableStep) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"E_Pa = 66e9", "E_Pa = 1e308"},
                                 {"rho_kg_m3 = 2700.0", "rho_kg_m3 = 1e-300"}}) {
    std::ifstream in(dir / "materials.toml");
    std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const std::string original = t;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(dir / "materials.toml") << t;
    const std::string m = error_of(kGoodCase);
    EXPECT_NE(m.find("materials.Al6061.E_Pa / rho_kg_m3"), std::string::npos) << m;
    EXPECT_NE(m.find("stable time step"), std::string::npos) << m;
    std::ofstream(dir / "materials.toml") << original;
  }
}

// Empty and special files are refused by name, not read as an empty case.
TEST_F(CaseErrors, EmptyAndSpecialFilesAreRefused) {
  auto refused = [](const std::string& path, const std::string& why) {
    try {
      read_case(path);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted " << path;
  };
  refused(write("empty.toml", ""), "the file is empty");
  refused(dir.string(), "not a regular file");
  refused("/dev/null", "not a regular file");
  refused("/dev/zero", "not a regular file");
  refused((dir / "missing.toml").string(), "cannot be opened");
}

TEST_F(CaseErrors, UnknownTopLevelKey) {
  const std::string m = error_of(std::string("forse_N = 3\n") + kGoodCase);
  EXPECT_NE(m.find("case.toml:1:"), std::string::npos) << m;
  EXPECT_NE(m.find("'forse_N'"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed: problem"), std::string::npos) << m;
}

TEST_F(CaseErrors, UnknownKeyInSection) {
  const std::string m = error_of(variant("n = 4", "n = 4\nforce = 2"));
  EXPECT_NE(m.find("case.toml:12: key 'grain.force'"), std::string::npos) << m;
  EXPECT_NE(m.find("force_N"), std::string::npos) << m; // the allowed list helps with the typo
}

TEST_F(CaseErrors, WrongType) {
  const std::string m = error_of(variant("nx = 20", "nx = \"20\""));
  EXPECT_NE(m.find("case.toml:7: key 'block.nx' = \"20\": must be an integer in [3, 100000]"),
            std::string::npos)
      << m;
}

TEST_F(CaseErrors, FloatForInteger) {
  const std::string m = error_of(variant("ny = 10", "ny = 10.5"));
  EXPECT_NE(m.find("key 'block.ny' = 10.5: must be an integer"), std::string::npos) << m;
}

TEST_F(CaseErrors, GrainLargerThanBlock) {
  const std::string m = error_of(variant("n = 4", "n = 30"));
  EXPECT_NE(m.find("case.toml:11: key 'grain.n' = 30: must be an integer in [1, 18]"),
            std::string::npos)
      << m;
}

TEST_F(CaseErrors, GrainOffCentreParity) {
  const std::string m = error_of(variant("n = 4", "n = 5"));
  EXPECT_NE(m.find("key 'grain.n' = 5: must have the parity of block.nx = 20"), std::string::npos)
      << m;
}

TEST_F(CaseErrors, NegativeSpacing) {
  const std::string m = error_of(variant("spacing_m = 10e-6", "spacing_m = -1e-5"));
  EXPECT_NE(m.find("case.toml:4: key 'lattice.spacing_m' = -1e-05: must be in [1e-09, 0.01]"),
            std::string::npos)
      << m;
}

TEST_F(CaseErrors, UnknownChoice) {
  const std::string m = error_of(variant("stencil = \"moore\"", "stencil = \"hexagonal\""));
  EXPECT_NE(m.find("key 'lattice.stencil' = \"hexagonal\": must be one of \"moore\", "
                   "\"von_neumann\""),
            std::string::npos)
      << m;
}

TEST_F(CaseErrors, UnknownMaterial) {
  const std::string m = error_of(variant("material = \"Al6061\"", "material = \"Unobtainium\""));
  EXPECT_NE(m.find("case.toml:6: key 'block.material' = \"Unobtainium\": not in"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("known: Al6061"), std::string::npos) << m;
}

TEST_F(CaseErrors, MissingSection) {
  std::string s = kGoodCase;
  s = s.substr(0, s.find("[block]")) + s.substr(s.find("[grain]"));
  const std::string m = error_of(s);
  EXPECT_NE(m.find("key 'block' = (missing): required section"), std::string::npos) << m;
}

TEST_F(CaseErrors, MissingRequiredKey) {
  const std::string m = error_of(variant("force_N = 0.01\n", ""));
  EXPECT_NE(m.find("key 'grain.force_N' = (missing): required; must be > 0"), std::string::npos)
      << m;
}

TEST_F(CaseErrors, TimeStepAboveStableLimit) {
  const std::string m = error_of(variant("", "[solver]\ndt_s = 1e-3"));
  EXPECT_NE(m.find("case.toml:14: key 'solver.dt_s' = 0.001: must be in (0, "), std::string::npos)
      << m;
  EXPECT_NE(m.find("the stable limit"), std::string::npos) << m;
}

TEST_F(CaseErrors, FemSectionIsValidatedToo) {
  std::string m = error_of(variant("", "[fem]\ndegree = 3"));
  EXPECT_NE(m.find("case.toml:14: key 'fem.degree' = 3: must be an integer in [1, 2]"),
            std::string::npos)
      << m;
  m = error_of(variant("", "[fem]\nloading = \"hammer\""));
  EXPECT_NE(m.find("key 'fem.loading' = \"hammer\": must be one of \"grain\", \"punch\", "
                   "\"patch\""),
            std::string::npos)
      << m;
  m = error_of(variant("", "[fem]\nmesh = 2"));
  EXPECT_NE(m.find("key 'fem.mesh' = (unknown key)"), std::string::npos) << m;
}

// The [fem] choices are enums named once: every name reads back as its choice, and the
// case file's values are read into them (the reader's error lists the same names).
template <class Choice> void expect_names_round_trip(std::size_t n) {
  const std::vector<const char*>& names = fem_choice_names<Choice>();
  ASSERT_EQ(names.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(fem_choice<Choice>(names[k]), Choice(k)) << names[k];
    EXPECT_STREQ(to_string(Choice(k)), names[k]);
  }
  EXPECT_THROW((void)fem_choice<Choice>("hammer"), std::invalid_argument);
}

TEST_F(CaseErrors, FemChoicesAreNamedOnceAndReadIntoEnums) {
  expect_names_round_trip<FemLoading>(3);
  expect_names_round_trip<PatchProfile>(2);
  expect_names_round_trip<FemConstants>(2);
  expect_names_round_trip<FemSolver>(3);
  EXPECT_STREQ(to_string(FemSolver::automatic), "auto");
  const CaseFile c =
      read_case(write("case.toml", variant("", "[fem]\nloading = \"patch\"\npatch_profile = "
                                               "\"elliptical\"\nconstants = \"lattice\"\n"
                                               "linear_solver = \"amg\"")));
  EXPECT_EQ(c.pressed_sand.fem.loading, FemLoading::patch);
  EXPECT_EQ(c.pressed_sand.fem.patch_profile, PatchProfile::elliptical);
  EXPECT_EQ(c.pressed_sand.fem.constants, FemConstants::lattice);
  EXPECT_EQ(c.pressed_sand.fem.linear_solver, FemSolver::amg);
}

TEST_F(CaseErrors, SyntaxError) {
  const std::string m = error_of(variant("nx = 20", "nx = = 20"));
  EXPECT_NE(m.find("case.toml:7: key '(syntax)'"), std::string::npos) << m;
  EXPECT_NE(m.find("not valid TOML"), std::string::npos) << m;
}

TEST_F(CaseErrors, MissingFile) {
  try {
    read_case((dir / "nope.toml").string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos);
  }
}

// Material-table errors: a custom table beside the case.
class MaterialErrors : public CaseErrors {
protected:
  std::string error_of_material(const std::string& row) {
    write("materials.toml", "[Al6061]\n" + row);
    return error_of(kGoodCase);
  }
};

const char* kGoodMetal = "E_Pa = 66e9\nsigma_y_Pa = 300e6\nsigma_T_Pa = 349e6\neps_f = 0.15\n"
                         "rho_kg_m3 = 2700.0\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

TEST_F(MaterialErrors, NonPositiveModulus) {
  const std::string m = error_of_material(replace(kGoodMetal, "E_Pa = 66e9", "E_Pa = 0"));
  EXPECT_NE(m.find("materials.toml:2: key 'Al6061.E_Pa' = 0: must be > 0"), std::string::npos) << m;
}

TEST_F(MaterialErrors, TensileStrengthBelowYield) {
  const std::string m =
      error_of_material(replace(kGoodMetal, "sigma_T_Pa = 349e6", "sigma_T_Pa = 200e6"));
  EXPECT_NE(m.find("key 'Al6061.sigma_T_Pa' = 200000000: must be >= 3e+08 (tensile strength may "
                   "not be below yield)"),
            std::string::npos)
      << m;
}

TEST_F(MaterialErrors, FractureStrainNotAboveYieldStrain) {
  const std::string m = error_of_material(replace(kGoodMetal, "eps_f = 0.15", "eps_f = 0.004"));
  EXPECT_NE(m.find("key 'Al6061.eps_f' = 0.004: must be in (0.00454545, 10]"), std::string::npos)
      << m;
  EXPECT_NE(m.find("must exceed the yield strain"), std::string::npos) << m;
}

TEST_F(MaterialErrors, UnknownMaterialKey) {
  const std::string m = error_of_material(std::string(kGoodMetal) + "hardness = 3\n");
  EXPECT_NE(m.find("materials.toml:7: key 'Al6061.hardness' = (unknown key)"), std::string::npos)
      << m;
}

} // namespace
} // namespace msdm
