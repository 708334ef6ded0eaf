#include "run_log.hpp"
#include "read_text.hpp"

#include "msdm/version.hpp"
#include "msdm_reports/atomic_file.hpp"

#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace msdm::runner {

namespace fs = std::filesystem;

namespace {
std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}
double seconds_between(std::chrono::steady_clock::time_point a,
                       std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
} // namespace

StepRowsFile::StepRowsFile(fs::path file, std::string header, std::size_t step_column, bool resume,
                           std::size_t resumed_step)
    : file_(std::move(file)), header_(std::move(header)) {
  if (!resume)
    return;
  if (!fs::exists(file_)) {
    starts_late_ = resumed_step > 0;
    return;
  }
  std::istringstream in(read_text(file_));
  std::string line;
  std::getline(in, line); // header
  while (std::getline(in, line)) {
    // The step is the field after step_column commas.
    std::size_t a = 0;
    bool whole = true;
    for (std::size_t k = 0; k < step_column && whole; ++k) {
      const std::size_t comma = line.find(',', a);
      whole = comma != std::string::npos;
      a = comma + 1;
    }
    if (!whole || a >= line.size())
      continue;
    if (std::stoull(line.substr(a, line.find(',', a) - a)) <= resumed_step)
      rows_ += line + "\n";
  }
}

void StepRowsFile::add(const std::string& line) {
  rows_ += line;
}

void StepRowsFile::write() const {
  reports::write_text_atomically(file_, header_ + rows_);
}

RunLog::RunLog(fs::path file, const G65Case& c, const std::string& run_name, bool resume,
               std::size_t resumed_step, std::size_t passes_before)
    : file_(std::move(file)), last_(std::chrono::steady_clock::now()) {
  if (resume && fs::exists(file_)) {
    logged_passes_ = passes_before;
    text_ = read_text(file_);
    // An extended run (more grains asked of a finished one) resumes at its next pass.
    text_ += fmt::format("resumed {} from the checkpoint at step {} (pass {} of {} grains)\n",
                         utc_now(), resumed_step, passes_before + 1, c.grains);
    return;
  }
  text_ = fmt::format("msdm run {}\ncase: {}\nrun: {}\nresolved inputs: resolved_case.txt\n"
                      "started: {}\n{} preset, {} on {}, {} grains, load {:g} N, speed {:g} m/s\n",
                      MSDM_VERSION, c.file, run_name, utc_now(), to_string(c.preset), c.sand.name,
                      c.specimen.name, c.grains, c.load_N, c.speed_m_s);
}

bool RunLog::passes_done(const AbrasionSim& sim) {
  const auto& passes = sim.passes();
  const std::size_t before = logged_passes_;
  for (; logged_passes_ < passes.size(); ++logged_passes_) {
    const PassResult& p = passes[logged_passes_];
    const auto now = std::chrono::steady_clock::now();
    text_ +=
        fmt::format("pass {}/{}: {} steps, worn {} sites, sand damage {:.1f} %, KE/IE {:.3g}, "
                    "{} bonds broken, {:.1f} s\n",
                    logged_passes_ + 1, sim.spec().grains, p.steps, p.worn_sites, p.sand_damage_pct,
                    p.ke_ie_ratio(), p.broken_bonds, seconds_between(last_, now));
    last_ = now;
  }
  return logged_passes_ > before;
}

void RunLog::line(const std::string& text) {
  text_ += text + "\n";
}

void RunLog::write() const {
  reports::write_text_atomically(file_, text_);
}

} // namespace msdm::runner
