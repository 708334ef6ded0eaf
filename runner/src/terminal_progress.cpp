#include "terminal_progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace msdm::runner {

TerminalProgress::TerminalProgress(bool quiet) : active_(!quiet && ::isatty(STDERR_FILENO)) {}
TerminalProgress::~TerminalProgress() {
  done();
}

void TerminalProgress::update(const std::string& line) {
  if (!active_)
    return;
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  dirty_ = true;
}

void TerminalProgress::done() {
  if (active_ && dirty_)
    std::fprintf(stderr, "\n");
  dirty_ = false;
}

} // namespace msdm::runner
