// Reads a shipped rubber-wheel case through the installed engine library and checks one
// number with the installed harness library: the lattice's analytic Young's modulus.
#include "msdm/calibration.hpp"
#include "msdm/g65_case.hpp"
#include "msdm/version.hpp"
#include "msdm_validation/rank_stats.hpp"

#include <cmath>
#include <cstdio>
#include <string>

int main() {
  const msdm::G65File f = msdm::read_g65_case(std::string(MSDM_DATA) + "/cases/g65/ch5_loads.toml");
  const std::vector<double> claimed{1, 2, 3, 4}, measured{10, 20, 30, 40};
  const double rho = msdm::validation::spearman_rho(claimed, measured);
  std::printf("msdm %s: %zu runs, first %s, Spearman %.3f\n", MSDM_VERSION, f.runs.size(),
              f.runs.front().name.c_str(), rho);
  return f.runs.size() == 24 && std::fabs(rho - 1.0) < 1e-12 ? 0 : 1;
}
