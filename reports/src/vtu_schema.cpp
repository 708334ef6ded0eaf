#include "msdm_reports/vtu_schema.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace msdm::reports {

namespace {
constexpr std::string_view kFloat = "float64", kInt = "int32", kByte = "uint8", kText = "string";
} // namespace

std::string_view to_string(VtuData where) {
  return where == VtuData::point ? "point" : where == VtuData::cell ? "cell" : "field";
}

const std::vector<VtuArray>& lattice_vtu_arrays() {
  using enum VtuData;
  static const std::vector<VtuArray> arrays = {
      {"displacement", point, 3, kFloat, "m",
       "current minus reference position (Warp By Vector shows the deformed lattice)"},
      {"tr_eps", point, 1, kFloat, "-",
       "volumetric strain at the site (NaN where its intact bonds do not span the plane)"},
      {"det_F_minus_1", point, 1, kFloat, "-", "det F - 1 at the site (NaN as tr_eps)"},
      {"phase", point, 1, kInt, "-", "the site's material, an index into phase_names"},
      {"body", point, 1, kInt, "-", "the body the site belongs to (0: the specimen or block)"},
      {"fixed", point, 1, kInt, "-", "bit 1: x fixed, bit 2: y fixed"},
      {"active", point, 1, kInt, "-", "0 once the site was worn away"},
      {"site_id", point, 1, kInt, "-", "the site's lattice index (as in the movie frames)"},
      {"kind", cell, 1, kByte, "-", "0 a lattice square (quad), 1 a bond (line)"},
      {"cell_volumetric_strain", cell, 1, kFloat, "-",
       "squares: area change (NaN with a failed or cut edge bond); bonds: NaN"},
      {"bond_failed", cell, 1, kInt, "-", "bonds: 1 failed by the bond law, else 0; squares: -1"},
      {"bond_cut", cell, 1, kInt, "-",
       "bonds: 1 cut when a worn piece was taken out, else 0; squares: -1"},
      {"bond_kind", cell, 1, kInt, "-",
       "bonds: the phase of a bond inside one phase, -1 between two phases; squares: -2"},
      {"bond_plastic_strain", cell, 1, kFloat, "-",
       "bonds: accumulated plastic stretch over the bond length; squares: NaN"},
      {"bond_force_N", cell, 1, kFloat, "N", "bonds: axial force, tension positive; squares: NaN"},
      {"phase_names", field, 1, kText, "-", "phase index -> material name"},
  };
  return arrays;
}

const std::vector<VtuArray>& frame_vtu_arrays() {
  using enum VtuData;
  static const std::vector<VtuArray> arrays = {
      {"site_id", point, 1, kInt, "-",
       "the site's lattice index, the same in every frame and in final.vtu"},
      {"body", point, 1, kInt, "-", "0 the specimen, then the grains"},
      {"phase", point, 1, kInt, "-", "the site's material (final.vtu's phase_names)"},
      {"velocity_m_s", point, 3, kFloat, "m/s", "site velocity"},
      {"speed_m_s", point, 1, kFloat, "m/s", "its magnitude"},
      {"bond_failed", cell, 1, kInt, "-", "1 failed by the bond law, else 0"},
      {"bond_cut", cell, 1, kInt, "-", "1 cut when a worn piece was taken out, else 0"},
      {"bond_plastic_strain", cell, 1, kFloat, "-",
       "accumulated plastic stretch over the bond length"},
  };
  return arrays;
}

const VtuArray& declared_array(const std::vector<VtuArray>& arrays, std::string_view name) {
  for (const VtuArray& a : arrays)
    if (a.name == name)
      return a;
  throw std::logic_error(fmt::format("VTK array '{}' is written but not declared "
                                     "(reports/src/vtu_schema.cpp)",
                                     name));
}

std::string vtu_markdown(const std::vector<VtuArray>& arrays) {
  std::string md = "| array | data | components | type | unit | meaning |\n"
                   "|---|---|---|---|---|---|\n";
  for (const VtuArray& a : arrays)
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", a.name, to_string(a.where),
                      a.components, a.type, a.unit, a.meaning);
  return md;
}

} // namespace msdm::reports
