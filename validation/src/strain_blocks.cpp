#include "msdm_validation/strain_blocks.hpp"

#include <string>
#include <string_view>
#include <utility>

namespace msdm::validation {

namespace {
constexpr std::string_view kFloat = "float64", kText = "string";

std::string declared(std::string_view name) {
  return std::string(reports::declared_array(strain_block_arrays(), name).name);
}
} // namespace

const std::vector<reports::VtuArray>& report_vtm_root_arrays() {
  using enum reports::VtuData;
  static const std::vector<reports::VtuArray> arrays = {
      {"convergence.{study}.{constants}.{metric}", field, 1, kFloat, "-",
       "the convergence study's metrics (summary.md's table; rel_l2.rN at refinement N, the "
       "observed orders)"},
      {"{comparison}.{constants}.{part}.{metric}", field, 1, kFloat, "-",
       "a comparison's metric as in summary.json (part: whole, window, window_no_corners, "
       "corners, like_estimator.window..., and for snapshots grain_frame.window..., "
       "time_window.window..., against_at_rest.window..., at_rest.window...; metric: rel_l2, "
       "pearson_r, "
       "sign_agreement, max_abs_error, min_distance_m; snapshots' part grain_contact: "
       "fy_instant_over_load, fy_mean_over_load, fy_min_over_load, fy_max_over_load, "
       "fy_time_window_over_load, fx_instant_over_load, fx_mean_over_load)"},
      {"gate.{name}", field, 1, kText, "-", "a gate's status and message"},
  };
  return arrays;
}

const std::vector<reports::VtuArray>& strain_block_arrays() {
  using enum reports::VtuData;
  static const std::vector<reports::VtuArray> arrays = [] {
    std::vector<reports::VtuArray> a = {
        {"tr_eps_msdm", point, 1, kFloat, "-",
         "MSDM's volumetric strain at the site (NaN where its bonds cannot carry one)"},
        {"tr_eps_fem", point, 1, kFloat, "-", "the FEM's, projected, at the same site"},
        {"difference", point, 1, kFloat, "-", "MSDM minus FEM (NaN where either is not finite)"},
        {"in_window", point, 1, kFloat, "-", "1 inside the contact window, else 0"},
        {"tr_eps_msdm_grain_frame", point, 1, kFloat, "-",
         "rubber-wheel snapshots only: MSDM's field averaged in the grain's frame (summary.md)",
         true},
        {"tr_eps_msdm_time_window", point, 1, kFloat, "-",
         "rubber-wheel snapshots only: MSDM's field averaged over the time window (summary.md)",
         true},
        {"tr_eps_msdm_at_rest", point, 1, kFloat, "-",
         "rubber-wheel snapshots only: MSDM's field of the static counterpart on the same "
         "lattice, at rest (summary.md)",
         true},
    };
    // The block's own metrics, whole block and window.
    static const std::string names[] = {"whole.rel_l2",          "whole.pearson_r",
                                        "whole.max_abs_error",   "whole.sign_agreement",
                                        "whole.min_distance_m",  "window.rel_l2",
                                        "window.pearson_r",      "window.max_abs_error",
                                        "window.sign_agreement", "window.min_distance_m"};
    for (const std::string& n : names)
      a.push_back({n, field, 1, kFloat, n.ends_with("_m") ? "m" : "-",
                   "this comparison's metric (as in summary.json)"});
    return a;
  }();
  return arrays;
}

reports::FieldBlock strain_block(const std::string& name, const SiteField& f,
                                 const std::vector<double>& fem, const FieldMetrics& whole,
                                 const FieldMetrics& window, const std::vector<double>& grain_frame,
                                 const std::vector<double>& time_window,
                                 const std::vector<double>& at_rest) {
  reports::FieldBlock b;
  b.name = name;
  b.nx = f.nx;
  b.ny = f.ny;
  // A site where either field is not finite (MSDM's strain where bonds cannot carry one) has
  // a NaN difference, so the maps and ParaView show it as missing rather than as a value.
  std::vector<double> diff(f.tr_eps.size()), win(f.tr_eps.size());
  for (std::size_t k = 0; k < f.at.size(); ++k) {
    b.X.push_back(f.at[k].x);
    b.Y.push_back(f.at[k].y);
    diff[k] = f.tr_eps[k] - fem[k];
    win[k] = f.window[k] ? 1.0 : 0.0;
  }
  b.arrays = {{declared("tr_eps_msdm"), f.tr_eps},
              {declared("tr_eps_fem"), fem},
              {declared("difference"), diff},
              {declared("in_window"), win}};
  if (!grain_frame.empty())
    b.arrays.push_back({declared("tr_eps_msdm_grain_frame"), grain_frame});
  if (!time_window.empty())
    b.arrays.push_back({declared("tr_eps_msdm_time_window"), time_window});
  if (!at_rest.empty())
    b.arrays.push_back({declared("tr_eps_msdm_at_rest"), at_rest});
  for (const auto& [where, m] : {std::pair{"whole", &whole}, std::pair{"window", &window}}) {
    const std::string p = std::string(where) + ".";
    b.numbers.push_back({declared(p + "rel_l2"), m->rel_l2});
    b.numbers.push_back({declared(p + "pearson_r"), m->pearson_r});
    b.numbers.push_back({declared(p + "max_abs_error"), m->max_abs_error});
    b.numbers.push_back({declared(p + "sign_agreement"), m->sign_agreement});
    b.numbers.push_back({declared(p + "min_distance_m"), m->min_distance_m});
  }
  return b;
}

} // namespace msdm::validation
