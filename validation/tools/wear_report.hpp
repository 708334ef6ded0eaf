#pragma once
// The wear suite's report: summary.md (calibration, one row per claim with the MSDM verdict,
// its robustness and Archard's), claims.csv, summary.json, junit.xml. Returns the exit code.

#include "msdm_validation/wear_suite.hpp"

#include <filesystem>
#include <string>

namespace msdm::validation {

int write_wear_report(const WearSuiteSpec& spec, const WearSuiteResult& res,
                      const std::filesystem::path& out, const std::string& gates_file,
                      double seconds);

} // namespace msdm::validation
