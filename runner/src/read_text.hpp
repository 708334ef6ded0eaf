#pragma once
// A whole file as text (binary, unchanged); empty when it cannot be read: callers check that
// the file exists where its absence means something.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace msdm::runner {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace msdm::runner
