#include "msdm/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace msdm {

std::string Range::describe() const {
  auto num = [](double v) { return fmt::format("{:g}", v); };
  std::string s;
  if (std::isinf(lo) && std::isinf(hi))
    s = "any number";
  else if (std::isinf(hi))
    s = fmt::format("must be {} {}", lo_open ? ">" : ">=", num(lo));
  else if (std::isinf(lo))
    s = fmt::format("must be {} {}", hi_open ? "<" : "<=", num(hi));
  else
    s = fmt::format("must be in {}{}, {}{}", lo_open ? "(" : "[", num(lo), num(hi),
                    hi_open ? ")" : "]");
  if (!why.empty())
    s += " (" + why + ")";
  return s;
}

TomlReader::TomlReader(const toml::table& table, std::string file, std::string prefix, int line)
    : table_(table), file_(std::move(file)), prefix_(std::move(prefix)), line_(line) {}

std::string TomlReader::dotted(const char* key) const {
  return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
}

InputLocation TomlReader::where(const char* key) const {
  InputLocation w{file_, line_};
  if (const toml::node* n = table_.get(key); n && n->source().begin.line > 0)
    w.line = int(n->source().begin.line); // a copied node (an array item) has no source
  return w;
}

void TomlReader::fail(const char* key, const std::string& value, const std::string& allowed) const {
  throw InputError(where(key), dotted(key), value, allowed);
}

void TomlReader::allow(std::initializer_list<const char*> keys) const {
  allow(std::vector<const char*>(keys));
}

void TomlReader::allow(const std::vector<const char*>& keys) const {
  for (const auto& [k, node] : table_) {
    const std::string name(k.str());
    const bool known =
        std::any_of(keys.begin(), keys.end(), [&](const char* a) { return name == a; });
    if (known)
      continue;
    std::string list;
    for (const char* a : keys)
      list += (list.empty() ? "" : ", ") + std::string(a);
    InputLocation w{file_, int(node.source().begin.line)};
    throw InputError(w, dotted(name.c_str()), "(unknown key)",
                     "not a key of this section; allowed: " + list);
  }
}

namespace {
// A value as the user would recognise it: numbers in shortest round-trip form, strings quoted.
std::string show(const toml::node& n) {
  if (n.is_table())
    return "(a table)";
  if (n.is_array())
    return "(an array)";
  if (auto f = n.value_exact<double>())
    return fmt::format("{}", *f);
  if (auto i = n.value_exact<int64_t>())
    return fmt::format("{}", *i);
  if (auto s = n.value_exact<std::string>())
    return "\"" + *s + "\"";
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}
} // namespace

std::string TomlReader::shown(const char* key) const {
  const toml::node* n = table_.get(key);
  return n ? show(*n) : "(absent)";
}

template <class T> void TomlReader::record(const char* key, T value) const {
  if (!resolved_)
    return;
  toml::table* t = resolved_.get();
  std::string rest = prefix_;
  while (!rest.empty()) {
    const std::size_t dot = rest.find('.');
    const std::string part = rest.substr(0, dot);
    rest = dot == std::string::npos ? std::string() : rest.substr(dot + 1);
    if (!t->contains(part))
      t->insert(part, toml::table{});
    t = (*t)[part].as_table();
  }
  t->insert_or_assign(key, value);
}

double TomlReader::number(const char* key, const Range& r) const {
  const toml::node* n = table_.get(key);
  if (!n)
    fail(key, "(missing)", "required; " + r.describe());
  double v;
  if (auto f = n->value_exact<double>())
    v = *f;
  else if (auto i = n->value_exact<int64_t>())
    v = double(*i);
  else
    fail(key, show(*n), "must be a number; " + r.describe());
  if (!std::isfinite(v) || !r.contains(v))
    fail(key, show(*n), r.describe());
  record(key, v);
  return v;
}

double TomlReader::number(const char* key, double fallback, const Range& r) const {
  if (has(key))
    return number(key, r);
  record(key, fallback);
  return fallback;
}

long TomlReader::integer(const char* key, long lo, long hi, const std::string& why) const {
  const toml::node* n = table_.get(key);
  const std::string range =
      fmt::format("must be an integer in [{}, {}]{}", lo, hi, why.empty() ? "" : " (" + why + ")");
  if (!n)
    fail(key, "(missing)", "required; " + range);
  auto i = n->value_exact<int64_t>();
  if (!i || *i < lo || *i > hi)
    fail(key, show(*n), range);
  record(key, *i);
  return long(*i);
}

long TomlReader::integer(const char* key, long fallback, long lo, long hi,
                         const std::string& why) const {
  if (has(key))
    return integer(key, lo, hi, why);
  record(key, int64_t(fallback));
  return fallback;
}

bool TomlReader::boolean(const char* key, bool fallback) const {
  const toml::node* n = table_.get(key);
  if (!n) {
    record(key, fallback);
    return fallback;
  }
  auto b = n->value_exact<bool>();
  if (!b)
    fail(key, show(*n), "must be true or false");
  record(key, *b);
  return *b;
}

std::string TomlReader::string(const char* key) const {
  const toml::node* n = table_.get(key);
  if (!n)
    fail(key, "(missing)", "required; a string");
  auto s = n->value_exact<std::string>();
  if (!s)
    fail(key, show(*n), "must be a string");
  record(key, *s);
  return *s;
}

std::string TomlReader::string(const char* key, const std::string& fallback) const {
  if (has(key))
    return string(key);
  record(key, fallback);
  return fallback;
}

std::string TomlReader::choice(const char* key, const std::string& fallback,
                               std::initializer_list<const char*> allowed) const {
  return choice(key, fallback, std::vector<const char*>(allowed));
}

std::string TomlReader::choice(const char* key, const std::string& fallback,
                               const std::vector<const char*>& allowed) const {
  const std::string v = string(key, fallback);
  std::string list;
  for (const char* a : allowed) {
    if (v == a)
      return v;
    list += (list.empty() ? "\"" : ", \"") + std::string(a) + "\"";
  }
  fail(key, "\"" + v + "\"", "must be one of " + list);
}

TomlReader TomlReader::table(const char* key, bool required) const {
  static const toml::table empty;
  const toml::node* n = table_.get(key);
  if (!n) {
    if (required)
      fail(key, "(missing)", "required section");
    TomlReader r(empty, file_, dotted(key), line_);
    r.resolved_ = resolved_;
    return r;
  }
  const toml::table* t = n->as_table();
  if (!t)
    fail(key, show(*n), "must be a table ([" + dotted(key) + "])");
  TomlReader r(*t, file_, dotted(key), int(n->source().begin.line));
  r.resolved_ = resolved_;
  return r;
}

std::vector<TomlReader::ArrayItem> TomlReader::array_items(const char* key) const {
  const toml::node* n = table_.get(key);
  if (!n)
    fail(key, "(missing)", "required; an array");
  const toml::array* a = n->as_array();
  if (!a || a->empty())
    fail(key, show(*n), "must be a non-empty array, e.g. [1, 2, 3]");
  std::vector<ArrayItem> out;
  for (const toml::node& item : *a) {
    ArrayItem t;
    item.visit([&](auto&& v) { t.table.insert(key, v); });
    t.line = item.source().begin.line > 0 ? int(item.source().begin.line) : where(key).line;
    out.push_back(std::move(t));
  }
  return out;
}

TomlReader TomlReader::item_reader(const ArrayItem& item) const {
  return TomlReader(item.table, file_, prefix_, item.line);
}

toml::table parse_toml_file(const std::string& path) {
  // Only a regular, non-empty file is an input: a directory, /dev/null, /dev/zero or a FIFO
  // would otherwise read as an empty table (or never end), and every key would look missing.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError({path, 0}, "(file)", "\"" + path + "\"", "cannot be opened for reading");
  if (!std::filesystem::is_regular_file(status))
    throw InputError({path, 0}, "(file)", "\"" + path + "\"",
                     "not a regular file (a directory, device or pipe)");
  if (std::filesystem::file_size(path, ec) == 0)
    throw InputError({path, 0}, "(file)", "\"" + path + "\"", "the file is empty");
  std::ifstream in(path);
  if (!in)
    throw InputError({path, 0}, "(file)", "\"" + path + "\"", "cannot be opened for reading");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError({path, int(e.source().begin.line)}, "(syntax)", std::string(e.description()),
                     "not valid TOML");
  }
}

std::vector<const toml::table*> array_of_tables(const toml::table& root, const TomlReader& reader,
                                                const char* key) {
  std::vector<const toml::table*> out;
  if (const toml::array* a = root[key].as_array())
    for (const toml::node& n : *a)
      if (const toml::table* t = n.as_table())
        out.push_back(t);
  if (root.contains(key) && out.empty())
    reader.fail(key, "(given)", fmt::format("must be an array of tables ([[{}]])", key));
  return out;
}

} // namespace msdm
