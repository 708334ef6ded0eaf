#pragma once
// The folder a tool writes (--out), claimed before any solve: it must be a non-empty path that
// is a folder or can be made one, and writable; while the claim lives the folder is locked
// (flock on <dir>/.msdm.lock, which holds the owner's pid), so a second tool writing into the
// same folder is refused instead of leaving a mix of two runs. Refusals are msdm::InputError
// naming '--out' (exit code 2 in the tools), thrown before anything is computed or written.

#include <exception>
#include <filesystem>

namespace msdm::reports {

// Whether 'dir' holds anything but a lock file (a folder of an earlier run).
bool has_results(const std::filesystem::path& dir);

class OutputFolder {
public:
  // lock = false for the secondary MPI ranks, which write into the folder rank 0 holds.
  explicit OutputFolder(const std::filesystem::path& dir, bool lock = true);
  ~OutputFolder();
  // Removes everything in the folder but the lock (--overwrite), while holding the lock.
  void clear_contents() const;
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

private:
  std::filesystem::path dir_, lock_path_;
  int fd_ = -1;
  bool created_ = false;
  int exceptions_at_claim_ = std::uncaught_exceptions();
};

} // namespace msdm::reports
