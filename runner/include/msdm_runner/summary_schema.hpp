#pragma once
// The keys of a rubber-wheel run's summary.json, declared once: path, type, unit, meaning and
// which preset writes it. `msdm schema summary.json` prints them for docs/outputs.md (tested
// against the doc), and check_summary_keys() holds a written file against them (tested on a
// physical and a thesis-preset run), so the docs cannot drift from the writer.

#include "msdm/g65_case.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace msdm::runner {

// The value types a key may hold (JsonKey::type).
namespace json_types {
inline constexpr std::string_view kString = "string", kNumber = "number", kInteger = "integer",
                                  kBoolean = "boolean", kNumberOrNull = "number or null",
                                  kIntegers = "integers", kNumbers = "numbers",
                                  kStrings = "strings", kNumberRows = "arrays of numbers",
                                  kObject = "object", kObjects = "array of objects";
} // namespace json_types

// every: each run writes the key; physical / thesis: only runs of that preset; open: an object
// whose keys vary with the case (the case file echoed, the swept keys), its own keys unchecked.
enum class KeyScope { every, physical, thesis, open };

struct JsonKey {
  std::string path; // dots between keys, [] for the elements of an array of objects
  std::string_view type, unit, meaning;
  KeyScope scope = KeyScope::every;
};

const std::vector<JsonKey>& g65_summary_keys();
// A pressed-sand run's summary.json (every key written by every run).
const std::vector<JsonKey>& pressed_sand_summary_keys();
// A thesis-code replica run's summary.json (preset "thesis_code").
const std::vector<JsonKey>& thesis_code_summary_keys();

// The Markdown table of a declaration, and of g65_summary_keys().
std::string summary_markdown(const std::vector<JsonKey>& keys);
std::string g65_summary_markdown();

// The paths in a summary (objects by key, arrays of objects as [] over all their elements;
// below an open key nothing), and what is wrong with them against the declaration for a run of
// 'preset': an undeclared key, a declared one missing, or a value of another type. Empty when
// the file is as declared.
std::vector<std::string> check_summary_keys(const nlohmann::json& summary,
                                            const std::vector<JsonKey>& keys, Preset preset);
// Against g65_summary_keys().
std::vector<std::string> check_summary_keys(const nlohmann::json& summary, Preset preset);

} // namespace msdm::runner
