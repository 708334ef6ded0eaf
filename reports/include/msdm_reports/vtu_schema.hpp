#pragma once
// The arrays of the VTK files, declared once: name, where (point, cell or field data),
// components, value type, unit and meaning. The writers create their arrays from these
// declarations (an undeclared name is a programming error), `msdm schema lattice.vtu` and
// `msdm schema frame.vtu` print them for docs/outputs.md (tested against the doc), and a test
// reads written files back and compares their arrays with the declarations both ways.

#include <string>
#include <string_view>
#include <vector>

namespace msdm::reports {

enum class VtuData { point, cell, field };
// "point", "cell" or "field".
std::string_view to_string(VtuData where);

struct VtuArray {
  std::string_view name;
  VtuData where;
  int components;
  std::string_view type, unit, meaning;
  // Written only by some blocks or files (the meaning says which); the check then does not
  // ask for it, but still checks its kind and size where it is written.
  bool optional = false;
};

// lattice.vtu (pressed sand) and final.vtu (rubber wheel): one layout.
const std::vector<VtuArray>& lattice_vtu_arrays();
// The movie frames (movie/*.vtu).
const std::vector<VtuArray>& frame_vtu_arrays();

// The declaration of 'name' in 'arrays'; std::logic_error when there is none.
const VtuArray& declared_array(const std::vector<VtuArray>& arrays, std::string_view name);

std::string vtu_markdown(const std::vector<VtuArray>& arrays);

} // namespace msdm::reports
