#pragma once
// Results are written under a temporary name in the same folder and renamed into place, so a
// crash never leaves a half-written file under the final name.

#include <filesystem>
#include <functional>
#include <string>

namespace msdm::reports {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

} // namespace msdm::reports
