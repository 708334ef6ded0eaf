#pragma once
// Comparison of two scalar fields on common points (architecture.md, "The harness"):
// relative L2 error, Pearson r, maximum absolute error and where, the fraction of points whose
// sign agrees, and the distance between the most compressive (minimum) points.

#include <cstddef>
#include <string>
#include <vector>

namespace msdm::validation {

struct Point2 {
  double x = 0, y = 0;
};

struct FieldMetrics {
  std::size_t points = 0;
  double rel_l2 = 0; // ||a - b|| / ||b||, b the reference
  double pearson_r = 0;
  double max_abs_error = 0;
  Point2 max_error_at;
  double sign_agreement = 0; // fraction of points with sign(a) == sign(b)
  double min_a = 0, min_b = 0;
  Point2 min_a_at, min_b_at;
  double min_distance_m = 0; // distance between the most compressive points
};

// 'a' is the field under test (MSDM), 'b' the reference (FEM); only points with mask true.
FieldMetrics compare_fields(const std::vector<double>& a, const std::vector<double>& b,
                            const std::vector<Point2>& at, const std::vector<bool>& mask);

// Observed order of convergence from errors on grids refined by 'ratio', by least squares of
// log(error) on log(h); and the grid convergence index of Roache (Celik et al. 2008) for a
// scalar on three grids (fine, medium, coarse), safety factor 1.25.
double observed_order(const std::vector<double>& h, const std::vector<double>& error);
struct Gci {
  double order = 0;    // apparent order from the three grids
  double gci_fine = 0; // relative, of the fine-grid value
  double extrapolated = 0;
  bool valid = false; // false when the three values do not converge monotonically
};
Gci grid_convergence_index(double fine, double medium, double coarse, double ratio);

} // namespace msdm::validation
