#pragma once
// Validated access to one TOML table of a case file.
//
// A section first declares every key it understands (allow); any other key is an error, so a
// typo never silently falls back to a default. Getters check type and range and throw
// InputError with file, line, the dotted key, the value and the allowed range.

#include "msdm/input_error.hpp"

#include <initializer_list>
#include <memory>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace msdm {

struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  std::string why; // appended to the message: what the range protects
  static Range positive(std::string why = {}) { return {0.0, INFINITY, true, false, why}; }
  static Range closed(double lo, double hi, std::string why = {}) {
    return {lo, hi, false, false, why};
  }
  // (lo, hi]
  static Range open_closed(double lo, double hi, std::string why = {}) {
    return {lo, hi, true, false, why};
  }
  // (lo, hi)
  static Range open(double lo, double hi, std::string why = {}) {
    return {lo, hi, true, true, why};
  }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const;
};

class TomlReader {
public:
  TomlReader(const toml::table& table, std::string file, std::string prefix, int line);

  // Every value a getter returns (given or the default) is also written into 'resolved' at its
  // dotted key, so the case can be printed back with every default filled in (msdm check
  // --dump). Sections opened with table() record too; sweep items (item_reader) do not.
  void record_into(std::shared_ptr<toml::table> resolved) { resolved_ = std::move(resolved); }

  // Declares the keys this section accepts; throws on any other.
  void allow(std::initializer_list<const char*> keys) const;
  void allow(const std::vector<const char*>& keys) const;

  bool has(const char* key) const { return table_.contains(key); }
  // Whether 'key' is present and holds a string (for a key that takes a number or a word).
  bool holds_string(const char* key) const {
    const toml::node* n = table_.get(key);
    return n && n->is_string();
  }
  // The value under 'key' as an error message shows it (for a key refused by another key's
  // value, where no getter reads it); "(absent)" when it is not there.
  std::string shown(const char* key) const;
  double number(const char* key, const Range& r) const;
  double number(const char* key, double fallback, const Range& r) const;
  long integer(const char* key, long lo, long hi, const std::string& why = {}) const;
  long integer(const char* key, long fallback, long lo, long hi, const std::string& why = {}) const;
  bool boolean(const char* key, bool fallback) const;
  std::string string(const char* key) const;
  std::string string(const char* key, const std::string& fallback) const;
  std::string choice(const char* key, const std::string& fallback,
                     std::initializer_list<const char*> allowed) const;
  std::string choice(const char* key, const std::string& fallback,
                     const std::vector<const char*>& allowed) const;
  // The items of a non-empty array under 'key', each as a one-key table {key = item}, so the
  // same getters (and error messages) serve a swept value and a single one.
  struct ArrayItem {
    toml::table table;
    int line = 0; // where the item is written (an array can span lines)
  };
  std::vector<ArrayItem> array_items(const char* key) const;
  // A reader over one of those item tables, reporting errors at the item's line.
  TomlReader item_reader(const ArrayItem& item) const;
  // A sub-table; an empty one when absent and not required.
  TomlReader table(const char* key, bool required) const;

  InputLocation where(const char* key) const;
  std::string dotted(const char* key) const;
  [[noreturn]] void fail(const char* key, const std::string& value,
                         const std::string& allowed) const;

private:
  template <class T> void record(const char* key, T value) const;

  const toml::table& table_;
  std::string file_, prefix_;
  int line_;
  std::shared_ptr<toml::table> resolved_;
};

// Parses a TOML file; syntax errors become InputError with the parser's line.
toml::table parse_toml_file(const std::string& path);

// The tables of an array of tables ([[key]]) of 'root' (read through 'reader'); none when the
// key is absent; an InputError when it is there but not an array of tables.
std::vector<const toml::table*> array_of_tables(const toml::table& root, const TomlReader& reader,
                                                const char* key);

} // namespace msdm
