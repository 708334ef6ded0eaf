#include "msdm/data_dir.hpp"

#include <filesystem>
#include <system_error>

namespace msdm {

namespace fs = std::filesystem;

std::string data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "msdm";
    if (fs::is_directory(installed / "validation", ec))
      return installed.string();
  }
  const fs::path source = MSDM_SOURCE_DIR;
  if (fs::is_directory(source / "validation", ec))
    return source.string();
  return {};
}

std::string shipped_file(const std::string& relative) {
  std::error_code ec;
  if (relative.empty() || fs::exists(relative, ec) || fs::path(relative).is_absolute())
    return relative;
  const std::string dir = data_dir();
  if (!dir.empty() && fs::exists(fs::path(dir) / relative, ec))
    return (fs::path(dir) / relative).string();
  return relative;
}

} // namespace msdm
