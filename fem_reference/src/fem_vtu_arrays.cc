#include "msdm_fem/fem_vtu_arrays.hpp"

namespace msdm::fem {

namespace {
// deal.II's DataOut writes single precision and puts every value at the vertices of the
// cell's patches: a cell value is repeated at its patch's points, so ParaView shows it as
// point data constant over the cell (the patch, subdivided by the element degree).
constexpr std::string_view kFloat = "float32";
} // namespace

const std::vector<reports::VtuArray>& fem_vtu_arrays() {
  using enum reports::VtuData;
  static const std::vector<reports::VtuArray> arrays = {
      {"displacement", point, 3, kFloat, "m",
       "FEM displacement (x, y, 0; Warp By Vector shows the deformed mesh)"},
      {"tr_eps", point, 1, kFloat, "-",
       "in-plane trace of the strain, the L2 projection onto the FE space (what sites.csv "
       "samples)"},
      {"stress_xx_Pa", point, 1, kFloat, "Pa", "stress xx, the cell's average, constant per cell"},
      {"stress_yy_Pa", point, 1, kFloat, "Pa", "stress yy, cell average"},
      {"stress_xy_Pa", point, 1, kFloat, "Pa", "stress xy, cell average"},
      {"strain_xx", point, 1, kFloat, "-", "small strain xx, cell average"},
      {"strain_yy", point, 1, kFloat, "-", "small strain yy, cell average"},
      {"strain_xy", point, 1, kFloat, "-", "small strain xy (tensor component), cell average"},
      {"tr_eps_cell", point, 1, kFloat, "-", "in-plane trace of the strain, cell average"},
      {"equivalent_plastic_strain", point, 1, kFloat, "-",
       "equivalent plastic strain, cell average"},
      {"material", point, 1, kFloat, "-", "0 the block, 1 the grain"},
  };
  return arrays;
}

std::string fem_vtu_name(std::string_view name) {
  return std::string(reports::declared_array(fem_vtu_arrays(), name).name);
}

} // namespace msdm::fem
