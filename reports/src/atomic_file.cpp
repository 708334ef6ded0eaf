#include "msdm_reports/atomic_file.hpp"

#include <atomic>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace msdm::reports {

namespace fs = std::filesystem;

void write_atomically(const fs::path& path, const std::function<void(const fs::path& tmp)>& write) {
  // Unique per process and per call, so two threads writing one name cannot collide.
  static std::atomic<unsigned long> serial{0};
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(serial.fetch_add(1));
  try {
    write(tmp);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void write_stream_atomically(const fs::path& path,
                             const std::function<void(std::ostream&)>& write) {
  write_atomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    write(out);
    out.close();
    // A full disk or a file-size limit shows here, and only here, for buffered streams.
    if (!out)
      throw std::runtime_error("cannot write " + path.string() +
                               " (disk full, quota or size limit?): nothing was put in its place");
  });
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  write_stream_atomically(path, [&](std::ostream& out) { out << text; });
}

void check_written(const fs::path& tmp, const fs::path& path, unsigned long vtk_error_code) {
  std::error_code ec;
  if (vtk_error_code != 0 || !fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0 || ec)
    throw std::runtime_error("cannot write " + path.string() +
                             " (disk full, quota or size limit?): nothing was put in its place");
}

} // namespace msdm::reports
