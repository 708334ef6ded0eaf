#include "msdm_reports/summary_header.hpp"

#include "msdm/version.hpp"

#include <iterator>
#include <string>

namespace msdm::reports {

nlohmann::json summary_header(std::string_view tool) {
  return {{"tool", std::string(tool)}, {"version", MSDM_VERSION}};
}

std::vector<JsonKey> with_summary_header(std::vector<JsonKey> keys) {
  using namespace json_types;
  const JsonKey header[] = {
      {"tool", kString, "", "the command that wrote the file (e.g. `msdm run`, `msdm-fem`)"},
      {"version", kString, "", "the toolkit's version and git commit (`--version`)"}};
  keys.insert(keys.begin(), std::begin(header), std::end(header));
  return keys;
}

} // namespace msdm::reports
