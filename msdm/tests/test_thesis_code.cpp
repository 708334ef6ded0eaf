// The thesis-code replica against its specification (shared/spec/thesis_code.md), one rule at a
// time, and the checks of its section 13 that need no reference output.
#include "msdm/g65_case.hpp"
#include "msdm/input_error.hpp"
#include "msdm/thesis_code.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace msdm;
using R = ThesisCodeReplica;
using S = ThesisCodeSwitches;

namespace {

ThesisCodeInput al6061() {
  return thesis_code_input(66e9, 300e6, 349e6, 0.15, 2700);
}

} // namespace

TEST(ThesisCodeInputLine, TableThreeOneRowsComeOutAsTheProgramsInputFiles) {
  // Section 2: the inputs used for Table 3-1, as the program's input files hold them.
  EXPECT_EQ(al6061().text, "0.6600 0.003369 1.0045455 1.1500 2.70");
  EXPECT_EQ(thesis_code_input(107e9, 278e6, 302e6, 0.17, 8890).text,
            "1.0700 0.001434 1.0025981 1.1700 8.89");
  EXPECT_EQ(thesis_code_input(194e9, 270e6, 670e6, 0.39, 8000).text,
            "1.9400 0.010293 1.0013918 1.3900 8.00");
  EXPECT_EQ(thesis_code_input(211e9, 340e6, 418e6, 0.36, 7850).text,
            "2.1100 0.002176 1.0016114 1.3600 7.85");
  const ThesisCodeInput in = al6061();
  EXPECT_EQ(in.Eem, 0.66);
  EXPECT_EQ(in.Epm, 0.003369);
  EXPECT_EQ(in.Km, 1.0045455);
  EXPECT_EQ(in.Kmf, 1.15);
  EXPECT_EQ(in.Ro, 2.70);
}

TEST(ThesisCodeArithmetic, RoundsHalfAwayFromZero) {
  EXPECT_EQ(round_half_away(54.5), 55);
  EXPECT_EQ(round_half_away(-54.5), -55);
  EXPECT_EQ(round_half_away(2.5), 3);
  EXPECT_EQ(round_half_away(2.4999999), 2);
}

TEST(ThesisCodeSetUp, ConstantsAndInitialState) {
  R r(al6061(), 1.0, S{});
  EXPECT_EQ(r.ad(), 29.0); // round(29 sqrt(1))
  EXPECT_EQ(r.qq(), 84);   // round(O + ad), O = round(109/2) = 55
  EXPECT_EQ(r.qq1(), 26);
  EXPECT_EQ(r.peak_load(), -(1.2 * std::sqrt(1.0)) / 5);
  EXPECT_EQ(r.contact_stiffness(), (2 * 0.7 * 0.66) / (0.7 + 0.66));
  EXPECT_EQ(r.metal_mass(), 0.07547 * 2.70);
  EXPECT_EQ(r.metal_position(1, 1).x, 1.0);
  EXPECT_EQ(r.metal_position(1, 1).y, 57.0); // j = 1 is the surface
  EXPECT_EQ(r.metal_position(109, 57).y, 1.0);
  EXPECT_EQ(r.metal_copy(109, 3, R::x1).flag, 0);
  EXPECT_EQ(r.metal_copy(40, 57, R::y2).flag, 0);
  EXPECT_EQ(r.metal_copy(40, 56, R::y2).flag, 1);
  EXPECT_EQ(r.metal_copy(40, 20, R::x1).Ly, 1.0045455 * 1.0);
  EXPECT_EQ(r.metal_copy(40, 20, R::x1).W, 1.0045455 - 1.0);
  for (int p = 1; p <= 6; ++p) { // all six particles start at the same spot
    EXPECT_EQ(r.sand_position(p, 1, 1).x, 84.0);
    EXPECT_EQ(r.sand_position(p, 3, 1).x, 86.0);
    EXPECT_EQ(r.sand_position(p, 1, 1).y, 60.0);
    EXPECT_EQ(r.sand_position(p, 1, 3).y, 58.0); // one spacing above the surface
  }
  // The guard of section 3: 2 ad > 109 stops the program.
  EXPECT_THROW(R(al6061(), 3.6, S{}), std::invalid_argument);
  EXPECT_NO_THROW(R(al6061(), 3.5, S{}));
}

TEST(ThesisCodeSetUp, FirstStepHasZeroLoadAndZeroContactForce) {
  R r(al6061(), 1.0, S{});
  ASSERT_TRUE(r.sand_step());
  // X = ad at entry, so Fny = 0; the sand's bottom row is exactly one spacing above the
  // surface, where the contact force is zero: nothing in the metal moves.
  for (int i = 1; i <= R::NXm; ++i)
    for (int j = 1; j <= R::NYm; ++j) {
      ASSERT_EQ(r.metal_position(i, j).x, double(i));
      ASSERT_EQ(r.metal_position(i, j).y, double(58 - j));
      ASSERT_EQ(r.metal_velocity(i, j).y, 0.0);
    }
  EXPECT_EQ(r.sand_position(1, 1, 1).x, 84.0 + (0.0 + -8.0) * 0.0025);
  EXPECT_EQ(r.sand_position(1, 1, 1).y, 60.0);
}

TEST(ThesisCodeTimeLoop, ReleaseScheduleAndSubStepCount) {
  R r(al6061(), 1.0, S{});
  // ZZ is 1 in sand steps 1 and 2, then 2..5 in steps 3-6, and 6 from step 7 on.
  const int expected_zz[] = {1, 1, 2, 3, 4, 5, 6, 6, 6, 6};
  long substeps = 0;
  for (int step = 0; step < 10; ++step) {
    EXPECT_EQ(r.active_particles(), expected_zz[step]) << "sand step " << step + 1;
    substeps += r.active_particles();
    ASSERT_TRUE(r.sand_step());
    EXPECT_EQ(r.metal_substeps(), substeps); // one metal sub-step per active particle
  }
  // Section 13: sub-steps = sum of ZZ over completed steps, plus those of a step cut by E1.
  const ThesisCodeResult res = r.run();
  EXPECT_EQ(res.end, "E1");
  // Steps 1-6 take 1+1+2+3+4+5 = 16 sub-steps, every later one 6; E1 can cut the last short.
  EXPECT_GE(res.metal_substeps, 6 * res.sand_steps - 20);
  EXPECT_LE(res.metal_substeps, 6 * res.sand_steps - 20 + 5);
}

TEST(ThesisCodeTimeLoop, WithTheLiteralScopeParticlesTwoToSixMoveExactlyWithTheDrift) {
  R r(al6061(), 1.0, S{});
  // Particle p >= 2 moves from sand step p + 1; its bond forces are never applied and its
  // contact never computed, so its x advances by (0 + Vax) dt per step, exactly.
  std::vector<std::array<double, 3>> x(7, {84.0, 85.0, 86.0}); // per particle, per column
  for (int step = 1; step <= 1500; ++step) {
    ASSERT_TRUE(r.sand_step());
    for (int p = 2; p <= 6; ++p)
      for (int i = 1; i <= 3; ++i) {
        double& xi = x[std::size_t(p)][std::size_t(i - 1)];
        if (step >= p + 1)
          xi = xi + (0.0 + -8.0) * 0.0025;
        for (int j = 1; j <= 3; ++j)
          ASSERT_EQ(r.sand_position(p, i, j).x, xi) << "particle " << p << " step " << step;
      }
  }
  // Particle 1 meets the specimen (the contact pushes it): its bottom row is not at the drift's x.
  bool pushed = false;
  for (int i = 1; i <= 3; ++i)
    pushed = pushed || r.sand_position(1, i, 3).x != x[2][std::size_t(i - 1)];
  EXPECT_TRUE(pushed);
}

namespace {
// An interior metal copy x1 of (50, 30) stretched to length L (its neighbour moved along x).
struct OneBond {
  R r{al6061(), 1.0, S{}};
  double stretch_to(double L) {
    r.metal_position_mut(51, 30).x = 50.0 + L;
    r.metal_new_positions_from_current();
    r.scratch()[0] = {-7.0, -7.0};
    r.metal_copy_update(50, 30, R::x1, 0);
    return r.scratch()[0].x;
  }
  const R::BondCopy& copy() const { return r.metal_copy(50, 30, R::x1); }
};
} // namespace

TEST(ThesisCodeBondCopy, ElasticPlasticFractureAndCompressionAsSectionEightOne) {
  const double Eem = 0.66, Epm = 0.003369, Km = 1.0045455, Kmf = 1.15;
  OneBond b;
  // Elastic: Eem (L - L0) along the bond.
  // (The neighbour sits at 50 + L, so L itself carries rounding of order 1e-14.)
  EXPECT_NEAR(b.stretch_to(1.002), Eem * 0.002, 1e-13);
  EXPECT_EQ(b.copy().L0, 1.0);
  // Plastic: past the yield length the rest length jumps by the whole excess A, the window
  // grows by (Epm/Eem) A, and in that step the copy carries Eem W_new + Epm A.
  const double W0 = Km - 1.0, L = 1.01, A = L - Km;
  const double f = b.stretch_to(L);
  const double W1 = W0 + (Epm / Eem) * A;
  EXPECT_NEAR(f, Eem * W1 + Epm * A, 1e-13);
  EXPECT_NEAR(b.copy().W, W1, 1e-13);
  EXPECT_NEAR(b.copy().L0, 1.0 + A, 1e-13);
  EXPECT_NEAR(b.copy().Ly, 1.0 + A + W1, 1e-13);
  EXPECT_EQ(b.copy().flag, 1);
  // Unloading: elastic about the new rest length, compression linear and never yielding.
  EXPECT_NEAR(b.stretch_to(1.0), Eem * (1.0 - (1.0 + A)), 1e-13);
  EXPECT_NEAR(b.stretch_to(0.5), Eem * (0.5 - (1.0 + A)), 1e-13);
  EXPECT_EQ(b.copy().flag, 1);
  EXPECT_NEAR(b.copy().L0, 1.0 + A, 1e-13);
  // Fracture past Kmf: zero force, flag 0; the partner's copy is a separate state.
  EXPECT_EQ(b.stretch_to(Kmf + 1e-6), 0.0);
  EXPECT_EQ(b.copy().flag, 0);
  EXPECT_EQ(b.r.metal_copy(51, 30, R::x2).flag, 1);
  // A broken copy assigns nothing: the slot keeps its stale value, even in compression.
  EXPECT_EQ(b.stretch_to(0.9), -7.0);
}

TEST(ThesisCodeSandCopies, BrokenCopiesRepelAndTheTwoSpecialCopies) {
  R r(al6061(), 1.0, S{});
  auto& F = r.scratch();
  // 8.2: a broken copy in compression still repels (Q9 literal).
  r.sand_flag(1, 2, 2, R::x1) = 0;
  r.sand_position_mut(1, 3, 2).x = r.sand_position(1, 2, 2).x + 0.9;
  r.sand_new_positions_from_current(1);
  r.sand_copy_update(1, 2, 2, R::x1, 0);
  EXPECT_NEAR(F[0].x, 0.7 * (0.9 - 1.0), 1e-14);
  // ... and a broken copy within 1 <= L <= 1.033 assigns nothing (stale slot).
  F[0] = {5.0, 5.0};
  r.sand_position_mut(1, 3, 2).x = r.sand_position(1, 2, 2).x + 1.01;
  r.sand_new_positions_from_current(1);
  r.sand_copy_update(1, 2, 2, R::x1, 0);
  EXPECT_EQ(F[0].x, 5.0);
  // A fracture clears the partner's copy too.
  r.sand_position_mut(1, 2, 3).y = r.sand_position(1, 2, 2).y - 1.05;
  r.sand_new_positions_from_current(1);
  r.sand_copy_update(1, 2, 2, R::y2, 1);
  EXPECT_EQ(F[1].y, 0.0);
  EXPECT_EQ(r.sand_flag(1, 2, 2, R::y2), 0);
  EXPECT_EQ(r.sand_flag(1, 2, 3, R::y1), 0);

  // 8.3a: (2,1)'s x2 copy is an unbreakable linear spring, whatever its flag.
  R a(al6061(), 1.0, S{});
  a.sand_flag(1, 2, 1, R::x2) = 0;
  a.sand_position_mut(1, 1, 1).x = a.sand_position(1, 2, 1).x - 1.2; // beyond fracture
  a.sand_new_positions_from_current(1);
  a.sand_copy_update(1, 2, 1, R::x2, 1);
  EXPECT_NEAR(a.scratch()[1].x, 0.7 * (-1.2) * (0.2 / 1.2), 1e-14);
  EXPECT_EQ(a.sand_flag(1, 2, 1, R::x2), 0);
  EXPECT_EQ(a.sand_flag(1, 1, 1, R::x1), 1); // no fracture, so no partner cleared

  // 8.3b: (1,3)'s y1 copy pushes in compression only once broken.
  R b(al6061(), 1.0, S{});
  b.sand_position_mut(1, 1, 2).y = b.sand_position(1, 1, 3).y + 0.8;
  b.sand_new_positions_from_current(1);
  b.scratch()[1] = {3.0, 3.0};
  b.sand_copy_update(1, 1, 3, R::y1, 1);
  EXPECT_EQ(b.scratch()[1].y, 3.0); // intact: nothing assigned
  b.sand_flag(1, 1, 3, R::y1) = 0;
  b.sand_copy_update(1, 1, 3, R::y1, 1);
  EXPECT_NEAR(b.scratch()[1].y, 0.7 * 0.8 * (-0.2 / 0.8), 1e-14);

  // Q9 regular: every copy as 8.2 with the flag respected in compression.
  S regular;
  regular.q9 = S::SandBonds::regular;
  R c(al6061(), 1.0, regular);
  c.sand_flag(1, 2, 1, R::x2) = 0;
  c.sand_position_mut(1, 1, 1).x = c.sand_position(1, 2, 1).x - 0.9;
  c.sand_new_positions_from_current(1);
  c.scratch()[1] = {4.0, 4.0};
  c.sand_copy_update(1, 2, 1, R::x2, 1);
  EXPECT_EQ(c.scratch()[1].x, 4.0);
}

TEST(ThesisCodeStaleSlots, ALostLowerBondCancelsTheUpperOneUnlessSlotsAreReset) {
  // Section 8.4: an interior site with a broken y2 copy keeps in slot 4 what the site above
  // wrote for the same bond, equal and opposite to its own y1 force: no net vertical force.
  auto run = [](S::Stale q3) {
    S sw;
    sw.q3 = q3;
    R r(al6061(), 1.0, sw);
    r.metal_position_mut(50, 29).y += 0.002; // stretch the bond above (50, 30)
    r.metal_copy(50, 30, R::y2).flag = 0;
    r.metal_new_positions_from_current();
    r.metal_bonds();
    return r.metal_internal_force(50, 30);
  };
  const R::Vec kept = run(S::Stale::kept);
  const R::Vec reset = run(S::Stale::reset);
  EXPECT_NEAR(kept.y, 0.0, 1e-15);
  EXPECT_NEAR(reset.y, 0.66 * 0.002, 1e-12); // pulled up by the stretched bond
}

TEST(ThesisCodeDeletion, AnyRiseAboveTheSurfaceDeletesUnlessSwitchedOff) {
  auto rise = [](S sw, double dy) {
    R r(al6061(), 1.0, sw);
    r.metal_new_positions_from_current();
    r.metal_new_position(40, 1).y = 57.0 + dy;
    r.delete_risen();
    return std::make_pair(r.deleted_count(), r.metal_deleted(40, 1) ? 1 : 0);
  };
  S literal;
  EXPECT_EQ(rise(literal, 1e-9), std::make_pair(1L, 1));
  EXPECT_EQ(rise(literal, 0.0), std::make_pair(0L, 0));
  S off;
  off.q6 = S::Deletion::off;
  EXPECT_EQ(rise(off, 5.0), std::make_pair(0L, 0));
  S threshold;
  threshold.q6 = S::Deletion::threshold;
  threshold.q6_threshold = 0.5;
  EXPECT_EQ(rise(threshold, 0.4), std::make_pair(0L, 0));
  EXPECT_EQ(rise(threshold, 0.6), std::make_pair(1L, 1));
  // Only the deleted site's own x1 and y2 copies are cleared.
  R r(al6061(), 1.0, literal);
  r.metal_new_positions_from_current();
  r.metal_new_position(40, 1).y = 57.5;
  r.delete_risen();
  EXPECT_EQ(r.metal_copy(40, 1, R::x1).flag, 0);
  EXPECT_EQ(r.metal_copy(40, 1, R::y2).flag, 0);
  EXPECT_EQ(r.metal_copy(40, 1, R::x2).flag, 1);
  EXPECT_EQ(r.metal_copy(41, 1, R::x2).flag, 1);
}

TEST(ThesisCodeWearCount, TheEdRegionOnAHandBuiltDamagePattern) {
  auto bare = [](R& r, int i, int j) {
    for (int c = 0; c < 4; ++c)
      r.metal_copy(i, j, R::Copy(c)).flag = 0;
  };
  auto count = [&](S::WearRegion q5) {
    S sw;
    sw.q5 = q5;
    R r(al6061(), 1.0, sw);
    bare(r, 60, 5);  // entry half, shallow
    bare(r, 50, 5);  // exit half, shallow
    bare(r, 50, 50); // exit half, deep (row index >= 49)
    bare(r, 100, 3); // entry half, far out
    return std::array<bool, 4>{r.in_wear_region(60, 5), r.in_wear_region(50, 5),
                               r.in_wear_region(50, 50), r.in_wear_region(100, 3)};
  };
  EXPECT_EQ(count(S::WearRegion::literal), (std::array<bool, 4>{true, false, true, true}));
  EXPECT_EQ(count(S::WearRegion::whole), (std::array<bool, 4>{true, true, true, true}));
  EXPECT_EQ(count(S::WearRegion::intent), (std::array<bool, 4>{true, true, false, false}));
  S sw;
  R r(al6061(), 1.0, sw);
  bare(r, 60, 5);
  bare(r, 50, 5);
  bare(r, 50, 50);
  EXPECT_EQ(r.count_ed(), 2);
  const ThesisCodeResult res = r.result();
  EXPECT_EQ(res.isolated_whole, 3);
  EXPECT_EQ(res.cluster_sites, 3); // each bare site is cut off, nothing else
  // A detached pair: two sites joined to each other only. Not counted by ed (its internal
  // copies are intact), counted as cut off.
  R pair(al6061(), 1.0, sw);
  for (int i : {70, 71}) {
    pair.metal_copy(i, 10, R::y1).flag = 0;
    pair.metal_copy(i, 10, R::y2).flag = 0;
  }
  pair.metal_copy(70, 10, R::x2).flag = 0;
  pair.metal_copy(71, 10, R::x1).flag = 0;
  EXPECT_EQ(pair.count_ed(), 0);
  EXPECT_EQ(pair.result().cluster_sites, 2);
}

TEST(ThesisCodeExit, NaNPastTheExitKeepsEOneFromFiringUnlessClamped) {
  S global;
  global.q1 = S::Scope::global;
  R nan_run(al6061(), 0.5, global);
  EXPECT_EQ(nan_run.run().end, "E2");
  EXPECT_TRUE(std::isnan(nan_run.sand_position(6, 2, 1).x));
  S clamped = global;
  clamped.q7 = S::OutsideLoad::clamp;
  R clamp_run(al6061(), 0.5, clamped);
  EXPECT_EQ(clamp_run.run().end, "E1");
  EXPECT_TRUE(std::isfinite(clamp_run.sand_position(6, 2, 1).x));
}

TEST(ThesisCodeDeterminism, SecondRunGivesTheSameCountsAndBondCopiesAgree) {
  S global;
  global.q1 = S::Scope::global;
  R a(al6061(), 2.0, global), b(al6061(), 2.0, global);
  const ThesisCodeResult ra = a.run(), rb = b.run();
  EXPECT_EQ(ra.ed, rb.ed);
  EXPECT_EQ(ra.kk, rb.kk);
  EXPECT_GT(ra.ed, 0);
  for (int i = 1; i <= R::NXm; ++i)
    for (int j = 1; j <= R::NYm; ++j)
      ASSERT_EQ(std::memcmp(&a.metal_position(i, j), &b.metal_position(i, j), sizeof(R::Vec)), 0);
  // Section 13: the two copies of one bond between interior sites have equal rest lengths,
  // windows and flags (the clamp and deletions aside).
  int compared = 0, plastic = 0;
  for (int i = 2; i < R::NXm - 1; ++i)
    for (int j = 2; j < R::NYm; ++j) {
      if (a.metal_deleted(i, j) || a.metal_deleted(i + 1, j))
        continue;
      const R::BondCopy& p = a.metal_copy(i, j, R::x1);
      const R::BondCopy& q = a.metal_copy(i + 1, j, R::x2);
      if (p.Ly >= 1.15 || q.Ly >= 1.15)
        continue; // clamped
      ASSERT_EQ(p.flag, q.flag) << i << "," << j;
      ASSERT_EQ(p.L0, q.L0) << i << "," << j;
      ASSERT_EQ(p.W, q.W) << i << "," << j;
      ++compared;
      plastic += p.L0 > 1.0 ? 1 : 0;
    }
  EXPECT_GT(compared, 5000);
  EXPECT_GT(plastic, 0);
}

TEST(ThesisCodeCase, SwitchesAreReadAndBadValuesRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "msdm_thesis_code_case";
  fs::create_directories(dir);
  auto write = [&](const std::string& body) {
    const fs::path p = dir / "case.toml";
    std::ofstream(p) << "problem = \"g65\"\npreset = \"thesis_code\"\nmaterials = \""
                     << MSDM_SOURCE_DIR << "/cases/materials.toml\"\n[specimen]\nmaterial = "
                     << "\"Al6061\"\n"
                     << body;
    return p.string();
  };
  const G65File f = read_g65_case(write("[thesis_code]\nQ1 = \"global\"\nQ5 = \"intent\"\n"));
  EXPECT_EQ(f.runs.front().c.thesis_code.q1, S::Scope::global);
  EXPECT_EQ(f.runs.front().c.thesis_code.q5, S::WearRegion::intent);
  EXPECT_EQ(f.runs.front().c.thesis_code.q2, S::SubSteps::per_particle);
  auto refused = [&](const std::string& body, const std::string& needle) {
    try {
      read_g65_case(write(body));
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << body;
  };
  refused("[thesis_code]\nQ13 = \"x\"\n", "thesis_code.Q13");
  refused("[thesis_code]\nQ1 = \"globall\"\n", "\"local\", \"global\"");
  refused("[thesis_code]\nQ11 = \"sequential\"\n", "needs Q1 = \"global\"");
  refused("[wheel]\nrelative_load = 3.6\n", "wheel.relative_load");
  refused("[specimen.nx]\n", "specimen");
  refused("[lattice]\nstencil = \"moore\"\n", "lattice");
}

TEST(ThesisCodeRelease, SequentialPassesOneParticleAtATime) {
  S seq;
  seq.q1 = S::Scope::global;
  seq.q11 = S::Release::sequential;
  seq.particles = 2;
  R r(al6061(), 0.5, seq);
  const ThesisCodeResult res = r.run();
  // One metal sub-step per sand step; two passes, each the crossing of one particle.
  EXPECT_EQ(res.metal_substeps, res.sand_steps);
  EXPECT_GT(res.sand_steps, 2 * 2 * 21 / 0.02); // two crossings of at least 2 ad = 42 columns
  EXPECT_EQ(res.particles_released, 2);
}
