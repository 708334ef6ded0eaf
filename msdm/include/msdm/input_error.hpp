#pragma once
// Errors in user input (case files, material tables, command-line values).
//
// Every message names where the bad value is (file and line when known), the key, the value
// given and what would have been allowed, so a user can fix the input without reading code.
// Tools map this exception to exit code 2 and write nothing.

#include <stdexcept>
#include <string>

namespace msdm {

struct InputLocation {
  std::string file; // empty when the value did not come from a file (command line)
  int line = 0;     // 0 when unknown
};

class InputError : public std::runtime_error {
public:
  InputError(const InputLocation& where, const std::string& key, const std::string& value,
             const std::string& allowed);
  const std::string& key() const { return key_; }

private:
  std::string key_;
};

} // namespace msdm
