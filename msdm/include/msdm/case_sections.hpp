#pragma once
// Case-file sections that several problems share (pressed sand, rubber wheel).

#include "msdm/case_spec.hpp"
#include "msdm/toml_reader.hpp"

#include <string>

namespace msdm {

// [lattice]: stencil, plane, spacing_m, thickness_m, refine, mass_scale, surface.
void read_lattice_section(const TomlReader& root, LatticeSpec& spec, int& refine,
                          double default_mass_scale, SurfaceRule default_surface);
// [bond_law]: plasticity, yield, fracture.
void read_bond_law_section(const TomlReader& root, BondLawOptions& law);
// The 'materials' key (relative to the case file) or cases' materials.toml beside it.
std::string resolve_materials_file(const TomlReader& root, const std::string& case_path);
// The material 'name' given under 'key' of r, or an InputError listing the known ones.
Material lookup_material(const MaterialTable& table, const TomlReader& r, const char* key,
                         const std::string& name);

} // namespace msdm
