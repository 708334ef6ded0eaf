#include "msdm_reports/output_folder.hpp"

#include "msdm/input_error.hpp"

#include <cerrno>
#include <cstring>
#include <exception>
#include <fcntl.h>
#include <fmt/format.h>
#include <string>
#include <sys/file.h>
#include <unistd.h>

namespace msdm::reports {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void refuse(const fs::path& dir, const std::string& why) {
  throw InputError({dir.string(), 0}, "--out", "\"" + dir.string() + "\"", why);
}
} // namespace

OutputFolder::OutputFolder(const fs::path& dir, bool lock) {
  if (dir.empty())
    refuse(dir, "an output folder is needed (an empty path is none)");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    refuse(dir, "exists and is not a folder");
  created_ = !fs::exists(dir, ec);
  dir_ = dir;
  fs::create_directories(dir, ec);
  if (ec)
    refuse(dir, "cannot be created: " + ec.message());
  // Writable: a probe file, removed at once (permission bits do not tell, e.g. for root or on a
  // read-only mount).
  const fs::path probe = dir / fmt::format(".msdm.probe-{}", ::getpid());
  const int p = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (p < 0)
    refuse(dir, std::string("is not writable: ") + std::strerror(errno));
  ::close(p);
  ::unlink(probe.c_str());
  if (!lock)
    return;
  lock_path_ = dir / ".msdm.lock";
  fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT, 0644);
  if (fd_ < 0)
    refuse(dir, std::string("cannot create its lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char owner[32] = {0};
    const ssize_t n = ::pread(fd_, owner, sizeof owner - 1, 0);
    ::close(fd_);
    fd_ = -1;
    refuse(dir, fmt::format("another msdm tool is writing into it (pid {}); wait for it or "
                            "choose another folder",
                            n > 0 ? std::string(owner, std::size_t(n)) : std::string("?")));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0)
    refuse(dir, std::string("cannot write its lock file: ") + std::strerror(errno));
}

bool has_results(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename() != ".msdm.lock")
      return true;
  return false;
}

void OutputFolder::clear_contents() const {
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (it->path() != lock_path_)
      fs::remove_all(it->path(), ec);
}

OutputFolder::~OutputFolder() {
  if (fd_ >= 0) {
    ::unlink(lock_path_.c_str()); // while still holding the lock, so no waiter sees a stale file
    ::close(fd_);
  }
  // Refused input found after the claim (an error thrown through us): a folder we made and
  // nothing was written into goes again, so bad input leaves no output at all.
  if (created_ && std::uncaught_exceptions() > exceptions_at_claim_) {
    std::error_code ec;
    fs::remove(dir_, ec); // only when empty
  }
}

} // namespace msdm::reports
