#include "msdm/input_error.hpp"

#include <fmt/format.h>

namespace msdm {

namespace {
std::string format_message(const InputLocation& where, const std::string& key,
                           const std::string& value, const std::string& allowed) {
  std::string place = where.file.empty() ? std::string("command line") : where.file;
  if (where.line > 0)
    place += fmt::format(":{}", where.line);
  return fmt::format("{}: key '{}' = {}: {}", place, key, value, allowed);
}
} // namespace

InputError::InputError(const InputLocation& where, const std::string& key, const std::string& value,
                       const std::string& allowed)
    : std::runtime_error(format_message(where, key, value, allowed)), key_(key) {}

} // namespace msdm
