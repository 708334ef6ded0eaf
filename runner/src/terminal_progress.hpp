#pragma once
// Progress lines on a terminal (stderr), nothing when stderr is not a terminal (CI logs).

#include <string>

namespace msdm::runner {

class TerminalProgress {
public:
  explicit TerminalProgress(bool quiet);
  ~TerminalProgress();
  void update(const std::string& line); // overwrites the current line
  void done();
  bool active() const { return active_; }

private:
  bool active_;
  bool dirty_ = false;
};

} // namespace msdm::runner
