#include "msdm_reports/json_schema.hpp"

#include "msdm/input_error.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>

namespace msdm::reports {

namespace {

using json = nlohmann::json;
using namespace json_types;

bool has_type(const json& v, std::string_view type) {
  auto all = [&](auto pred) {
    if (!v.is_array())
      return false;
    for (const json& e : v)
      if (!pred(e))
        return false;
    return true;
  };
  if (type == kString)
    return v.is_string();
  if (type == kNumber)
    return v.is_number();
  if (type == kInteger)
    return v.is_number_integer();
  if (type == kBoolean)
    return v.is_boolean();
  if (type == kNumberOrNull)
    return v.is_number() || v.is_null();
  if (type == kIntegers)
    return all([](const json& e) { return e.is_number_integer(); });
  if (type == kNumbers)
    return all([](const json& e) { return e.is_number(); });
  if (type == kStrings)
    return all([](const json& e) { return e.is_string(); });
  if (type == kNumberRows)
    return all([](const json& row) {
      return row.is_array() &&
             std::all_of(row.begin(), row.end(), [](const json& e) { return e.is_number(); });
    });
  if (type == kObject)
    return v.is_object();
  if (type == kObjects)
    return all([](const json& e) { return e.is_object(); });
  return false;
}

std::string_view scope_text(KeyScope s) {
  switch (s) {
  case KeyScope::physical:
    return "physical";
  case KeyScope::thesis:
    return "thesis";
  case KeyScope::open:
    return "every (keys vary)";
  case KeyScope::optional:
    return "when present";
  case KeyScope::every:
    break;
  }
  return "every";
}

} // namespace

std::string summary_markdown(const std::vector<JsonKey>& keys) {
  std::string md = "| key | type | unit | written by | meaning |\n|---|---|---|---|---|\n";
  for (const JsonKey& k : keys)
    md += fmt::format("| `{}` | {} | {} | {} | {} |\n", k.path, k.type,
                      k.unit.empty() ? "-" : k.unit, scope_text(k.scope), k.meaning);
  return md;
}

std::vector<std::string> check_json_keys(const nlohmann::json& summary,
                                         const std::vector<JsonKey>& keys, bool thesis_run) {
  std::map<std::string, const JsonKey*> declared;
  for (const JsonKey& k : keys)
    declared[k.path] = &k;
  const KeyScope other = thesis_run ? KeyScope::physical : KeyScope::thesis;
  std::vector<std::string> problems;
  std::set<std::string> seen;
  std::vector<std::string> empty_arrays;
  auto visit = [&](auto&& self, const json& object, const std::string& prefix) -> void {
    for (const auto& [name, value] : object.items()) {
      const std::string path = prefix.empty() ? name : prefix + "." + name;
      const auto it = declared.find(path);
      if (it == declared.end()) {
        problems.push_back(fmt::format("{}: not declared", path));
        continue;
      }
      const JsonKey& key = *it->second;
      seen.insert(path);
      if (key.scope == other)
        problems.push_back(fmt::format("{}: declared for {} runs only", path, scope_text(other)));
      if (!has_type(value, key.type)) {
        problems.push_back(
            fmt::format("{}: is {}, declared {}", path, value.type_name(), key.type));
        continue;
      }
      if (key.scope == KeyScope::open)
        continue;
      if (value.is_object())
        self(self, value, path);
      else if (key.type == kObjects) {
        if (value.empty())
          empty_arrays.push_back(path + "[]");
        for (const json& element : value)
          self(self, element, path + "[]");
      }
    }
  };
  visit(visit, summary, "");
  // An optional key that is absent takes its declared children with it.
  std::vector<std::string> absent;
  for (const JsonKey& k : keys)
    if (k.scope == KeyScope::optional && !seen.count(k.path))
      absent.push_back(k.path);
  auto below_absent = [&](const std::string& path) {
    for (const std::string& a : absent)
      if (path == a || path.rfind(a + ".", 0) == 0 || path.rfind(a + "[]", 0) == 0)
        return true;
    return false;
  };
  for (const JsonKey& k : keys) {
    if (seen.count(k.path) || k.scope == other || below_absent(k.path))
      continue;
    bool under_empty = false;
    for (const std::string& e : empty_arrays)
      under_empty = under_empty || k.path.rfind(e, 0) == 0;
    if (!under_empty)
      problems.push_back(fmt::format("{}: declared but not written", k.path));
  }
  return problems;
}

nlohmann::json read_json_file(const std::filesystem::path& written) {
  std::ifstream in(written);
  if (!in)
    throw InputError({written.string(), 0}, "--check", written.string(), "a readable JSON file");
  nlohmann::json js;
  try {
    in >> js;
  } catch (const std::exception& e) {
    throw InputError({written.string(), 0}, "--check", written.string(),
                     std::string("a JSON file (") + e.what() + ")");
  }
  return js;
}

int report_json_check(const std::filesystem::path& written, const nlohmann::json& js,
                      const std::vector<JsonKey>& keys, bool thesis_run) {
  const std::vector<std::string> problems = check_json_keys(js, keys, thesis_run);
  for (const std::string& p : problems)
    fmt::print("{}: {}\n", written.string(), p);
  if (problems.empty())
    fmt::print("{}: as declared ({} keys)\n", written.string(), keys.size());
  return problems.empty() ? 0 : 1;
}

int check_json_file(const std::filesystem::path& written, const std::vector<JsonKey>& keys,
                    bool thesis_run) {
  return report_json_check(written, read_json_file(written), keys, thesis_run);
}

} // namespace msdm::reports
