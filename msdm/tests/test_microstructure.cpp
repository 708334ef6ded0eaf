// Composite microstructures: the generator's fraction, non-overlap, fixed boundary and
// determinism, the refusal of an unreachable fraction, and a composite specimen in a g65 case
// (three phases, unlike-site bonds at the interfaces, failures counted by kind).

#include "msdm/abrasion.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/microstructure.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace msdm {
namespace {

TEST(Microstructure, FractionNonOverlapBoundaryDeterminism) {
  const int nx = 60, ny = 30, size = 3;
  const ParticleLayout a = place_particles(nx, ny, size, 0.2, 42);
  std::size_t sites = 0;
  for (std::uint8_t v : a.is_particle)
    sites += v;
  // Non-overlap: the particle sites are exactly particles x size^2.
  EXPECT_EQ(sites, std::size_t(a.particles) * size * size);
  EXPECT_EQ(a.particles, int(std::lround(0.2 * nx * ny / 9.0)));
  EXPECT_NEAR(a.achieved_fraction, 0.2, 9.0 / (nx * ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (i == 0 || i == nx - 1 || j == 0) {
        EXPECT_EQ(a.is_particle[std::size_t(j) * nx + i], 0) << "fixed edge at " << i << "," << j;
      }
  EXPECT_EQ(place_particles(nx, ny, size, 0.2, 42).is_particle, a.is_particle);
  EXPECT_NE(place_particles(nx, ny, size, 0.2, 43).is_particle, a.is_particle);
  EXPECT_EQ(place_particles(nx, ny, size, 0.0, 1).particles, 0);
}

TEST(Microstructure, UnreachableFractionIsRefused) {
  try {
    // Five 5 x 5 particles asked; the 18 x 9 free region holds three at most.
    place_particles(20, 10, 5, 0.6, 1);
    FAIL() << "60 % of 5 x 5 particles in 20 x 10 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("placed only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(place_particles(5, 4, 4, 0.1, 1), std::invalid_argument);
}

std::string composite_case(const std::string& specimen_extra) {
  return std::string("problem = \"g65\"\nmaterials = \"") + MSDM_SOURCE_DIR +
         "/cases/materials.toml\"\n[lattice]\nstencil = \"moore\"\nplane = \"strain\"\n"
         "spacing_m = 100e-6\n[specimen]\nmaterial = \"Al_matrix\"\nnx = 30\nny = 14\n" +
         specimen_extra + "[sand]\nmaterial = \"SiC\"\ngrains = 2\n[wheel]\nload_N = 130.0\n";
}

G65Case read(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("msdm_micro_" + name + ".toml");
  std::ofstream(p) << text;
  return read_g65_case(p.string()).runs.front().c;
}

TEST(Microstructure, CompositeSpecimenInAG65Case) {
  const G65Case c = read("composite", composite_case("reinforcement = \"SiC\"\n"
                                                     "reinforcement_fraction = 0.2\n"
                                                     "reinforcement_sites = 2\n"));
  AbrasionSim sim(c);
  const Lattice& lat = sim.lattice();
  ASSERT_EQ(lat.phases.size(), 3u);
  EXPECT_NEAR(sim.achieved_reinforcement_fraction(), 0.2, 4.0 / (30 * 14));
  bool unlike = false;
  for (const BondParams& p : lat.bond_classes)
    unlike = unlike || p.unlike;
  EXPECT_TRUE(unlike) << "matrix-particle bonds must use the unlike-site law";
  ASSERT_TRUE(sim.run({}));
  const AbrasionTotals t = sim.totals();
  EXPECT_GT(t.failed_matrix_bonds + t.failed_particle_bonds + t.failed_interface_bonds, 0u);
  // Without reinforcement nothing fails inside particles or at interfaces.
  AbrasionSim plain(read("plain", composite_case("")));
  ASSERT_TRUE(plain.run({}));
  EXPECT_EQ(plain.totals().failed_particle_bonds + plain.totals().failed_interface_bonds, 0u);
}

TEST(Microstructure, BadReinforcementInput) {
  EXPECT_THROW(read("no_material", composite_case("reinforcement_fraction = 0.2\n")), InputError);
  try {
    read("too_much", composite_case("reinforcement = \"SiC\"\nreinforcement_fraction = 0.6\n"
                                    "reinforcement_sites = 5\n"));
    FAIL() << "an unreachable fraction was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("specimen.reinforcement_fraction"), std::string::npos)
        << e.what();
  } // The interface strength: > 0 Pa or -1 (none); it reaches the unlike bonds' parameters.
  try {
    read("zero_sigma_i", composite_case("reinforcement = \"SiC\"\nreinforcement_fraction = 0.2\n"
                                        "interface_strength_Pa = 0.0\n"));
    FAIL() << "a zero interface strength was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("specimen.interface_strength_Pa"), std::string::npos)
        << e.what();
  }
  const G65Case c = read("sigma_i", composite_case("reinforcement = \"SiC\"\n"
                                                   "reinforcement_fraction = 0.2\n"
                                                   "interface_strength_Pa = 80e6\n"));
  EXPECT_EQ(c.lattice.interface_strength_Pa, 80e6);
  AbrasionSim sim(c);
  bool unlike_with_strength = false;
  for (const BondParams& p : sim.lattice().bond_classes)
    unlike_with_strength = unlike_with_strength || (p.unlike && p.f_interface_N < kNever);
  EXPECT_TRUE(unlike_with_strength);
}

} // namespace
} // namespace msdm
