#pragma once
// One run of the thesis-code replica (preset "thesis_code") into a run folder: summary.json
// (written last: it marks the run complete), final.vtu and, when asked, a movie of the run.

#include "msdm/g65_case.hpp"
#include "msdm_runner/run_record.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

namespace msdm::runner {

struct ReplicaRun {
  double seconds = 0.0;
  RunRecord record; // what its summary.json holds
};

ReplicaRun run_thesis_code(const SweepRun& run, const std::filesystem::path& dir);

} // namespace msdm::runner
