#include "msdm_validation/gates.hpp"

#include "msdm/input_error.hpp"
#include "msdm/toml_reader.hpp"

#include <fmt/format.h>

namespace msdm::validation {

std::vector<Gate> read_gates(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TomlReader top(root, path, "", 1);
  top.allow({"gate"});
  std::vector<Gate> out;
  const toml::array* arr = root["gate"].as_array();
  if (!arr)
    top.fail("gate", "(missing)", "an array of [[gate]] tables");
  for (std::size_t k = 0; k < arr->size(); ++k) {
    const toml::table* t = (*arr)[k].as_table();
    const int line = int((*arr)[k].source().begin.line);
    if (!t)
      throw InputError({path, line}, "gate", "(not a table)", "each gate is a [[gate]] table");
    TomlReader r(*t, path, fmt::format("gate[{}]", k), line);
    r.allow({"name", "metric", "kind", "better", "threshold", "baseline", "tolerance", "why"});
    Gate g;
    g.line = line;
    g.name = r.string("name");
    g.metric = r.string("metric");
    g.kind = r.choice("kind", "", {"regression", "goal"});
    g.better = r.choice("better", "", {"lower", "higher"});
    g.why = r.string("why");
    if (g.kind == "goal") {
      g.threshold = r.number("threshold", Range{});
      if (r.has("baseline") || r.has("tolerance"))
        r.fail("baseline", "(given)", "a goal gate has a threshold, not a baseline");
    } else {
      g.baseline = r.number("baseline", Range{});
      g.tolerance = r.number("tolerance", Range::closed(0, INFINITY));
      if (r.has("threshold"))
        r.fail("threshold", "(given)", "a regression gate has a baseline and a tolerance");
    }
    out.push_back(g);
  }
  return out;
}

std::vector<GateResult> evaluate_gates(const std::vector<Gate>& gates,
                                       const std::map<std::string, double>& metrics) {
  std::vector<GateResult> out;
  for (const Gate& g : gates) {
    GateResult r;
    r.gate = g;
    auto it = metrics.find(g.metric);
    if (it == metrics.end()) {
      r.status = GateStatus::missing;
      r.message = "metric '" + g.metric + "' was not computed by this run";
      out.push_back(r);
      continue;
    }
    r.value = it->second;
    const bool lower = g.better == "lower";
    if (g.kind == "goal") {
      // Inclusive: a goal "holds >= 1" on a 0/1 metric must be reachable.
      const bool met = lower ? r.value <= g.threshold : r.value >= g.threshold;
      r.status = met ? GateStatus::pass : GateStatus::goal_not_met;
      r.message = fmt::format("{} = {:.4g}, goal {} {:.4g}: {}", g.metric, r.value,
                              lower ? "<=" : ">=", g.threshold, met ? "met" : "goal not met");
    } else {
      const double limit = lower ? g.baseline + g.tolerance : g.baseline - g.tolerance;
      const bool ok = lower ? r.value <= limit : r.value >= limit;
      r.status = ok ? GateStatus::pass : GateStatus::fail;
      r.message =
          fmt::format("{} = {:.4g}, baseline {:.4g}, allowed {} {:.4g}: {}", g.metric, r.value,
                      g.baseline, lower ? "<=" : ">=", limit, ok ? "ok" : "REGRESSION");
    }
    out.push_back(r);
  }
  return out;
}

std::string to_string(GateStatus s) {
  switch (s) {
  case GateStatus::pass:
    return "pass";
  case GateStatus::fail:
    return "FAIL";
  case GateStatus::goal_not_met:
    return "goal not met";
  default:
    return "missing";
  }
}

} // namespace msdm::validation
