#pragma once
// Pieces of the run summaries (summary.json) that every problem writes the same way.

#include "msdm/bond_law.hpp"
#include "msdm/calibration.hpp"
#include "msdm/material.hpp"
#include "msdm_runner/run_record.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

namespace msdm::runner {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

inline json constants_json(const ElasticConstants& c) {
  return {{"C11_Pa", c.C11_Pa}, {"C12_Pa", c.C12_Pa}, {"C44_Pa", c.C44_Pa},
          {"E_Pa", c.E_Pa},     {"nu", c.nu},         {"isotropy_ratio", c.isotropy_ratio()}};
}

inline json bond_class_json(const BondParams& p) {
  auto finite = [](double v) { return std::isinf(v) ? json(nullptr) : json(v); };
  return {{"unlike", p.unlike},       {"L_m", p.L_m},
          {"k_e_N_m", p.k_e_N_m},     {"k_p_N_m", p.k_p_N_m},
          {"H_N_m", p.H_N_m},         {"f_y0_N", finite(p.f_y0_N)},
          {"eps_f", finite(p.eps_f)}, {"eps_cf", finite(p.eps_cf)},
          {"k_c_N_m", p.k_c_N_m},     {"f_interface_N", finite(p.f_interface_N)}};
}

} // namespace msdm::runner
