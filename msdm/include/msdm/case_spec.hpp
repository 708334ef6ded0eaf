#pragma once
// Case files (TOML) and the materials table, read and validated in full before anything is
// computed or written. One case file drives the engine and the FEM reference.

#include "msdm/lattice.hpp"
#include "msdm/material.hpp"
#include "msdm/relaxation.hpp"

#include <map>
#include <string>
#include <vector>

namespace msdm {

struct MaterialTable {
  std::string file;
  std::map<std::string, Material> by_name;
};
MaterialTable read_materials(const std::string& path);

// The FEM reference's choices, parsed once where the case file (or msdm-fem's command line) is
// read; each name is written once, in fem_choice_names() (msdm/src/case_spec.cpp).
enum class FemLoading { grain, punch, patch }; // elastic grain body, rigid flat punch, traction
enum class PatchProfile { uniform, elliptical };
enum class FemConstants {
  material,
  lattice
};                                               // E and real nu (validation); the lattice's own
                                                 // C11, C12, C44 (verification)
enum class FemSolver { automatic, direct, amg }; // automatic: AMG above 200 000 dofs

// The names a choice is written with, in enum order ("grain", "punch", "patch"; "auto" for
// FemSolver::automatic).
template <class Choice> const std::vector<const char*>& fem_choice_names();
template <> const std::vector<const char*>& fem_choice_names<FemLoading>();
template <> const std::vector<const char*>& fem_choice_names<PatchProfile>();
template <> const std::vector<const char*>& fem_choice_names<FemConstants>();
template <> const std::vector<const char*>& fem_choice_names<FemSolver>();
const char* to_string(FemLoading c);
const char* to_string(PatchProfile c);
const char* to_string(FemConstants c);
const char* to_string(FemSolver c);
// The choice a name stands for; std::invalid_argument naming the allowed ones otherwise.
template <class Choice> Choice fem_choice(const std::string& name);

// Options of the FEM reference ([fem] section); the engine ignores them.
struct FemSpec {
  int degree = 1; // Q1 or Q2
  int refine = 1; // elements per lattice spacing
  FemLoading loading = FemLoading::grain;
  PatchProfile patch_profile = PatchProfile::uniform;
  FemConstants constants = FemConstants::material;
  int load_steps = 1;
  double newton_tolerance = 1e-10; // on the residual relative to the load
  int max_newton_iterations = 50;
  int max_active_set_iterations = 50;
  FemSolver linear_solver = FemSolver::automatic;
  int adaptive_cycles = 0;        // Kelly refinement cycles after the first solve
  double adaptive_fraction = 0.2; // fraction of cells refined per cycle
};

// Lattice, bond-law and solver sections shared by every problem.
struct PressedSandCase {
  std::string file; // the case file as given
  std::string title;
  std::string materials_file;
  LatticeSpec lattice; // spacing already divided by 'refine'
  int refine = 1;
  Material block_material, grain_material;
  int nx = 0, ny = 0;   // block sites (after refinement)
  int grain_n = 0;      // grain edge in sites (after refinement)
  double force_N = 0.0; // total downward force on the grain's top row
  bool grain_guided = true;
  RelaxationOptions solver;
  InputLocation dt_location; // where solver.dt_s was given, for the stable-limit check
  FemSpec fem;
  std::string toml_json; // the case file echoed as JSON
};

struct CaseFile {
  std::string problem; // "pressed_sand"
  PressedSandCase pressed_sand;
};

CaseFile read_case(const std::string& path);

// A pressed-sand case as TOML with every value the reader used, given or default (msdm check
// --dump); the materials table by its absolute path.
std::string resolved_case_toml(const std::string& path);

// The 'problem' key of a case file ("pressed_sand" or "g65"), validated.
std::string read_problem_kind(const std::string& path);

// The materials table used when a case does not name one.
std::string default_materials_path(const std::string& case_path);

} // namespace msdm
