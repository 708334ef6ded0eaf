#include "msdm_validation/strain_blocks.hpp"

#include <utility>

namespace msdm::validation {

reports::FieldBlock strain_block(const std::string& name, const SiteField& f,
                                 const std::vector<double>& fem, const FieldMetrics& whole,
                                 const FieldMetrics& window) {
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
  b.arrays = {
      {"tr_eps_msdm", f.tr_eps}, {"tr_eps_fem", fem}, {"difference", diff}, {"in_window", win}};
  for (const auto& [where, m] : {std::pair{"whole", &whole}, std::pair{"window", &window}}) {
    const std::string p = std::string(where) + ".";
    b.numbers.push_back({p + "rel_l2", m->rel_l2});
    b.numbers.push_back({p + "pearson_r", m->pearson_r});
    b.numbers.push_back({p + "max_abs_error", m->max_abs_error});
    b.numbers.push_back({p + "sign_agreement", m->sign_agreement});
    b.numbers.push_back({p + "min_distance_m", m->min_distance_m});
  }
  return b;
}

} // namespace msdm::validation
