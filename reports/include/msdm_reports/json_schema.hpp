#pragma once
// A JSON file's keys declared once: path, type, unit, meaning and which runs write it. The
// declaring module's `schema` command prints the table for docs/outputs.md (tested against the
// doc), and check_json_keys() holds a written file against it (tested on written files), so
// the docs cannot drift from the writer. The declarations live with their writers (runner:
// the run folders; validation: the reports; fem_reference: msdm-fem's folders).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace msdm::reports {

// The value types a key may hold (JsonKey::type).
namespace json_types {
inline constexpr std::string_view kString = "string", kNumber = "number", kInteger = "integer",
                                  kBoolean = "boolean", kNumberOrNull = "number or null",
                                  kIntegers = "integers", kNumbers = "numbers",
                                  kStrings = "strings", kNumberRows = "arrays of numbers",
                                  kObject = "object", kObjects = "array of objects";
} // namespace json_types

// every: each file has the key; physical / thesis: only rubber-wheel runs of that preset; open:
// an object whose keys vary with the case (the case file echoed, the swept keys), its own keys
// unchecked; optional: written only when the report has it (e.g. a suite's convergence study),
// and when it is, its declared children are checked as every key.
enum class KeyScope { every, physical, thesis, open, optional };

struct JsonKey {
  std::string path; // dots between keys, [] for the elements of an array of objects
  std::string_view type, unit, meaning;
  KeyScope scope = KeyScope::every;
};

// The Markdown table of a declaration.
std::string summary_markdown(const std::vector<JsonKey>& keys);

// The paths in a file (objects by key, arrays of objects as [] over all their elements; below
// an open key nothing), and what is wrong with them against the declaration (for a thesis-preset
// run when thesis_run): an undeclared key, a declared one missing, or a value of another type.
// Empty when the file is as declared.
std::vector<std::string> check_json_keys(const nlohmann::json& file,
                                         const std::vector<JsonKey>& keys, bool thesis_run = false);

// WRITTEN parsed; msdm::InputError naming it when it is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& written);

// A tool's `schema FILE --check WRITTEN` on the file already read (js): prints one line per
// problem or "as declared", and returns the exit code (0 as declared, 1 not).
int report_json_check(const std::filesystem::path& written, const nlohmann::json& js,
                      const std::vector<JsonKey>& keys, bool thesis_run = false);

// Both: reads WRITTEN and reports.
int check_json_file(const std::filesystem::path& written, const std::vector<JsonKey>& keys,
                    bool thesis_run = false);

} // namespace msdm::reports
