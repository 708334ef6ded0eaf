#pragma once
// Which tool wrote a JSON report and which build of the toolkit it was: the keys every
// summary.json (and ladder.json, figures.json) opens with, written and declared here once, so
// no report can leave them out and their meaning reads the same in docs/outputs.md.

#include "msdm_reports/json_schema.hpp"

#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

namespace msdm::reports {

// {"tool": tool, "version": the toolkit's version and commit}; the writer adds its own keys.
nlohmann::json summary_header(std::string_view tool);

// A file's declaration opened with theirs: summary_header's keys, then 'keys'.
std::vector<JsonKey> with_summary_header(std::vector<JsonKey> keys);

} // namespace msdm::reports
