#pragma once
// Gates (validation/gates.toml): each names a metric, a threshold and why.
//  kind = "regression": the metric may not get worse than 'baseline' by more than 'tolerance'
//                        (absolute); a failure fails the run.
//  kind = "goal":       the accuracy the toolkit aims for ('threshold'); unmet it is reported
//                        as "goal not met" with the measured number and does not fail the run.
// 'better' says which direction is an improvement ("lower" or "higher").

#include <map>
#include <string>
#include <vector>

namespace msdm::validation {

struct Gate {
  std::string name, metric, kind, better, why;
  double threshold = 0, baseline = 0, tolerance = 0;
  int line = 0;
};

enum class GateStatus { pass, fail, goal_not_met, missing };

struct GateResult {
  Gate gate;
  GateStatus status = GateStatus::missing;
  double value = 0;
  std::string message;
};

std::vector<Gate> read_gates(const std::string& path); // throws msdm::InputError
std::vector<GateResult> evaluate_gates(const std::vector<Gate>& gates,
                                       const std::map<std::string, double>& metrics);
std::string to_string(GateStatus s);

} // namespace msdm::validation
