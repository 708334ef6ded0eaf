#pragma once
// The keys of a rubber-wheel run's summary.json, declared once: path, type, unit, meaning and
// which preset writes it. `msdm schema summary.json` prints them for docs/outputs.md (tested
// against the doc), and check_summary_keys() holds a written file against them (tested on a
// physical and a thesis-preset run), so the docs cannot drift from the writer.

#include "msdm/g65_case.hpp"
#include "msdm_reports/json_schema.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace msdm::runner {

// The declaration types live with the other writers' (msdm_reports/json_schema.hpp).
namespace json_types = reports::json_types;
using reports::JsonKey;
using reports::KeyScope;
using reports::summary_markdown;

const std::vector<JsonKey>& g65_summary_keys();
// A pressed-sand run's summary.json (every key written by every run).
const std::vector<JsonKey>& pressed_sand_summary_keys();
// A thesis-code replica run's summary.json (preset "thesis_code").
const std::vector<JsonKey>& thesis_code_summary_keys();

// The Markdown table of g65_summary_keys().
std::string g65_summary_markdown();

// reports::check_json_keys() for a run of 'preset'.
std::vector<std::string> check_summary_keys(const nlohmann::json& summary,
                                            const std::vector<JsonKey>& keys, Preset preset);
// Against g65_summary_keys().
std::vector<std::string> check_summary_keys(const nlohmann::json& summary, Preset preset);

} // namespace msdm::runner
