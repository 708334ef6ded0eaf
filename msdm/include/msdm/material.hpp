#pragma once
// A material as the tensile tables give it. Hardness and the real Poisson ratio are carried
// for reports and for the FEM validation; the lattice uses only E, sigma_y, sigma_T, the
// strains and the density.

#include <string>

namespace msdm {

struct Material {
  std::string name;
  double E_Pa = 0.0;
  double sigma_y_Pa = 0.0;
  double sigma_T_Pa = 0.0; // tensile strength
  double eps_f = 0.0;      // fracture strain (tensile elongation)
  double eps_T = 0.0;      // strain at tensile strength; the tables give none, default eps_f
  double rho_kg_m3 = 0.0;
  double poisson = 0.3;      // real Poisson ratio, used by the FEM model-form comparison only
  bool brittle = false;      // elastic up to fracture at eps_f (sand, SiC): no plastic branch
  double hardness_HRC = 0.0; // reported, never a model input (0: not given)
  std::string source;

  double eps_y() const { return sigma_y_Pa / E_Pa; }
  // Plastic (hardening) slope of the bilinear curve, (sigma_T - sigma_y)/(eps_T - eps_y).
  double Ep_Pa() const { return brittle ? 0.0 : (sigma_T_Pa - sigma_y_Pa) / (eps_T - eps_y()); }
  bool operator==(const Material&) const = default;
};

} // namespace msdm
