#pragma once
// The strain-field suite (issue 4): MSDM against the FEM reference on the pressed-sand
// problem, from the same case files.
//  - comparison: MSDM and FEM with nodes on the lattice sites, FEM given the lattice's own
//    constants ("verification": discretisation error) and/or the material's E and real Poisson
//    ratio ("validation": model-form error), over the whole block and a contact window;
//  - convergence: MSDM at several refinements (grain and load fixed in physical units) against
//    one fine FEM solution of the continuum-limit geometry; observed order and GCI.

#include "msdm/case_spec.hpp"
#include "msdm_validation/field_metrics.hpp"

#include <map>
#include <string>
#include <vector>

namespace msdm::validation {

// Block-site field of one run: sites row by row (i fastest), as MSDM stores them.
struct SiteField {
  int nx = 0, ny = 0;
  std::vector<Point2> at;
  std::vector<double> tr_eps;
  std::vector<bool> window; // the contact window
};

struct Comparison {
  std::string name, constants; // constants: "lattice" (verification) or "material" (validation)
  std::string case_file;
  SiteField msdm;
  std::vector<double> fem; // FEM tr_eps at the same sites
  FieldMetrics whole, window;
  std::size_t msdm_iterations = 0;
  double msdm_seconds = 0, fem_seconds = 0;
  std::size_t fem_dofs = 0;
};

struct ConvergenceStudy {
  std::string name, case_file, constants;
  std::vector<int> refine;
  std::vector<double> h_m;
  std::vector<FieldMetrics> whole, window;
  double order_whole = 0, order_window = 0;
  int fem_refine = 0;
  std::size_t fem_dofs = 0;
  // GCI of the mean tr(eps) over the window (the peak strain sits at the grain's corner
  // singularity and does not converge, so it is reported but not used).
  Gci gci_mean_tr_eps;
  std::vector<double> min_tr_eps, mean_tr_eps;
  std::vector<SiteField> fields;        // MSDM per level
  std::vector<std::vector<double>> fem; // fine FEM sampled at each level's sites
};

struct SuiteSpec {
  struct Item {
    std::string name, case_file;
    std::vector<std::string> constants;
  };
  std::vector<Item> comparisons;
  std::vector<Item> dynamic; // rubber-wheel snapshots: g65 case files
  bool has_convergence = false;
  Item convergence;
  std::vector<int> refine{1, 2, 4};
  int fem_refine = 8;
};
SuiteSpec read_suite(const std::string& path); // paths resolved relative to the suite file

using Progress = void (*)(const std::string& what);

Comparison run_comparison(const std::string& name, const std::string& case_file,
                          const std::string& constants, Progress progress);
ConvergenceStudy run_convergence(const SuiteSpec& spec, Progress progress);

// Dynamic against static (issue 5): the specimen's volumetric strain at the moment the first
// grain of a rubber-wheel pass (g65 case, physical preset, a load low enough to stay elastic)
// crosses the contact centre, against the FEM of the same grain pressed statically there with
// the wheel's load at the centre. Shows what mass scaling, speed and the drive do to the field.
Comparison run_dynamic_snapshot(const std::string& name, const std::string& g65_case_file,
                                const std::string& constants, Progress progress);

// The contact window: |x| <= 1.5 w and within 1.5 w of the top, w the grain's width.
std::vector<bool> contact_window(const std::vector<Point2>& at, double grain_width_m, double top_m);

// Flat metric names for gates and reports, e.g. "moore_elastic.verification.window.rel_l2".
void add_metrics(std::map<std::string, double>& out, const Comparison& c);
void add_metrics(std::map<std::string, double>& out, const ConvergenceStudy& s);
std::string role(const std::string& constants); // "verification" or "validation"

} // namespace msdm::validation
