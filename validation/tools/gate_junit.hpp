#pragma once
// Gate results as JUnit XML (regressions and missing metrics are failures, unmet goals are
// skipped), shared by the strain and wear reports. Returns the number of failures.

#include "msdm_reports/field_report.hpp"
#include "msdm_validation/gates.hpp"

#include <filesystem>
#include <vector>

namespace msdm::validation {

inline int write_gate_junit(const std::vector<GateResult>& results,
                            const std::filesystem::path& path, const std::string& suite) {
  std::vector<reports::JUnitCase> cases;
  int failed = 0;
  for (const GateResult& g : results) {
    reports::JUnitCase jc{"msdm.validation." + g.gate.kind, g.gate.name,
                          reports::JUnitCase::Status::pass, g.message};
    if (g.status == GateStatus::fail || g.status == GateStatus::missing) {
      jc.status = reports::JUnitCase::Status::failure;
      ++failed;
    } else if (g.status == GateStatus::goal_not_met) {
      jc.status = reports::JUnitCase::Status::skipped;
    }
    cases.push_back(jc);
  }
  reports::write_junit(path, suite, cases);
  return failed;
}

} // namespace msdm::validation
