#pragma once
// fem.vtu's arrays, declared once (no deal.II here): ContactProblem::write_vtu names its data
// vectors from this list, `msdm-fem schema fem.vtu` prints it for docs/outputs.md, and
// `msdm-fem schema fem.vtu --check WRITTEN` holds a written file against it.

#include "msdm_reports/vtu_schema.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace msdm::fem {

const std::vector<reports::VtuArray>& fem_vtu_arrays();

// The declared name (std::logic_error when 'name' is not declared).
std::string fem_vtu_name(std::string_view name);

} // namespace msdm::fem
