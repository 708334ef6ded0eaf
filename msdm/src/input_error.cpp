#include "msdm/input_error.hpp"

#include <fmt/format.h>

namespace msdm {

namespace {
// A value pasted whole into a message can be 100 KB long: its start says enough.
std::string shortened(const std::string& value) {
  constexpr std::size_t kKeep = 120;
  if (value.size() <= kKeep + 40)
    return value;
  return value.substr(0, kKeep) + fmt::format("... ({} characters in all)", value.size());
}

std::string format_message(const InputLocation& where, const std::string& key,
                           const std::string& value, const std::string& allowed) {
  std::string place = where.file.empty() ? std::string("command line") : where.file;
  if (where.line > 0)
    place += fmt::format(":{}", where.line);
  return fmt::format("{}: key '{}' = {}: {}", place, key, shortened(value), allowed);
}
} // namespace

InputError::InputError(const InputLocation& where, const std::string& key, const std::string& value,
                       const std::string& allowed)
    : std::runtime_error(format_message(where, key, value, allowed)), key_(key) {}

} // namespace msdm
