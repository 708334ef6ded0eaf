#pragma once
// Results are written under a temporary name in the same folder and renamed into place, so a
// crash never leaves a half-written file under the final name.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace msdm::reports {

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);
void write_text_atomically(const std::filesystem::path& path, const std::string& text);
// 'write' fills a stream; its state after the close is checked (a full disk shows there).
void write_stream_atomically(const std::filesystem::path& path,
                             const std::function<void(std::ostream&)>& write);
// Throws unless 'tmp' is a non-empty regular file and the writer reported no error (VTK
// writers return 1 and set an error code on a full disk).
void check_written(const std::filesystem::path& tmp, const std::filesystem::path& path,
                   unsigned long vtk_error_code = 0);

} // namespace msdm::reports
