#pragma once
// Written VTK files held against their declarations (vtu_schema.hpp): read back with VTK's own
// readers, every array compared both ways by place, name, components and value type. The
// tools' `schema FILE --check WRITTEN` and the tests use it, so what ParaView opens is what
// docs/outputs.md lists.

#include "msdm_reports/vtu_schema.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::reports {

// What is wrong with an unstructured grid (.vtu) against 'arrays': an undeclared array, a
// declared one missing, or one of another place, component count or type. Empty when as
// declared. msdm::InputError when VTK cannot read the file.
std::vector<std::string> check_vtu_arrays(const std::filesystem::path& vtu,
                                          const std::vector<VtuArray>& arrays);

// The same for a multiblock (.vtm): the root's field data against 'root', every block's
// arrays against 'block'. A declared name holding "{...}" is a pattern: each brace stands for
// any non-empty text (the report's metrics and gates, named after the comparisons); a pattern
// may match no array.
std::vector<std::string> check_vtm_arrays(const std::filesystem::path& vtm,
                                          const std::vector<VtuArray>& root,
                                          const std::vector<VtuArray>& block);

// A tool's `schema FILE --check WRITTEN` for a VTK file: one line per problem or "as
// declared"; returns the exit code (0 as declared, 1 not).
int report_vtk_check(const std::filesystem::path& written, const std::vector<std::string>& problems,
                     std::size_t n_declared);

} // namespace msdm::reports
