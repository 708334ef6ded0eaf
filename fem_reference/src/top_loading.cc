#include "top_loading.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace msdm::fem::detail {

namespace {

// A pressure over |x - centre| <= half_width on the block's top: uniform, or elliptical with
// the same total force (Hertz's distribution, for the half-space comparison).
class TractionPatch final : public TopLoading {
public:
  using TopLoading::TopLoading;
  bool has_traction() const override { return true; }
  double traction_Pa(double x_m, double F_per_m) const override {
    const double a = s_.half_width_m, r = x_m - s_.centre_x_m;
    if (std::abs(r) > a)
      return 0.0;
    return s_.elliptical ? 2 * F_per_m / (M_PI * a) * std::sqrt(std::max(0.0, 1 - r * r / (a * a)))
                         : F_per_m / (2 * a);
  }
  // No contact pairs, so nothing is measured.
  void measure(ContactPair&, double, double, double) const override {}
};

// A rigid punch under force control: every candidate block-top node is tied to the reference
// node nearest the centre (plus the profile's offset) while in contact, and the force acts on
// that reference node, so the punch moves as one body without a dof of its own.
class RigidPunch final : public TopLoading {
public:
  using TopLoading::TopLoading;

  std::vector<ContactPair> find_pairs(const BoundaryNodes& nodes, double tol_m) override {
    // Candidates: the flat punch's width, or the search width given for a cylinder (all of the
    // top when none is given).
    NodesByX cand;
    for (const auto& [x, d] : nodes(kBlockTop, 1, false))
      if ((s_.radius_m > 0 && s_.half_width_m <= 0) ||
          std::abs(x - s_.centre_x_m) <= s_.half_width_m + tol_m)
        cand.emplace_back(x, d);
    if (cand.empty())
      throw std::invalid_argument("the punch covers no node of the block's top");
    const auto master = *std::min_element(cand.begin(), cand.end(), [&](auto a, auto b) {
      return std::abs(a.first - s_.centre_x_m) < std::abs(b.first - s_.centre_x_m);
    });
    std::vector<ContactPair> pairs;
    for (const auto& [x, d] : cand) {
      ContactPair p{d, master.second, x, profile(x) - profile(master.first)};
      p.is_master = d == master.second;
      pairs.push_back(p);
    }
    return pairs;
  }

  std::vector<std::pair<Dof, double>>
  nodal_forces(double F_per_m, const std::vector<ContactPair>& pairs) const override {
    std::vector<std::pair<Dof, double>> f;
    for (const ContactPair& p : pairs)
      if (p.is_master)
        f.emplace_back(p.master, -F_per_m);
    return f;
  }

  // The slave is a block node below the punch: pushed down, its internal force is negative.
  void measure(ContactPair& p, double f_slave, double u_slave, double u_master) const override {
    const bool touching = p.active || p.is_master;
    p.lambda = touching ? -f_slave : 0.0;
    p.gap = touching ? 0.0 : u_master + p.offset - u_slave;
  }

private:
  // Height of the punch's face above its lowest point: flat, or a cylinder's x^2 / 2R.
  double profile(double x) const {
    const double dx = x - s_.centre_x_m;
    return s_.radius_m > 0 ? dx * dx / (2 * s_.radius_m) : 0.0;
  }
};

// An elastic grain meshed above the block: its bottom nodes face block-top nodes at the same x
// (one pair each), and equal nodal forces push its top down; a guided grain's top is held in x,
// as MSDM's loading plate holds it.
class ElasticGrain final : public TopLoading {
public:
  explicit ElasticGrain(const ProblemSetup& s) : TopLoading(s) {
    const double tol = 1e-9 * std::min(*std::min_element(s.block.dx.begin(), s.block.dx.end()),
                                       *std::min_element(s.block.dy.begin(), s.block.dy.end()));
    if (s.grain_gap_m <= tol)
      throw std::invalid_argument("the grain mesh must start above the block (grain_gap_m > 0)");
  }

  const MeshedRect* second_body() const override { return &s_.grain; }

  std::vector<ContactPair> find_pairs(const BoundaryNodes& nodes, double tol_m) override {
    std::map<long long, Dof> block_by_x;
    for (const auto& [x, d] : nodes(kBlockTop, 1, false))
      block_by_x[std::llround(x / tol_m)] = d;
    std::vector<ContactPair> pairs;
    for (const auto& [x, d] : nodes(kGrainBottom, 1, false)) {
      auto it = block_by_x.find(std::llround(x / tol_m));
      if (it == block_by_x.end())
        throw std::invalid_argument("grain bottom node has no block node at the same x");
      pairs.push_back({d, it->second, x, 0.0});
    }
    top_y_.clear();
    for (const auto& [x, d] : nodes(kGrainTop, 1, false))
      top_y_.push_back(d);
    top_x_.clear();
    for (const auto& [x, d] : nodes(kGrainTop, 0, true))
      top_x_.push_back(d);
    return pairs;
  }

  std::vector<Dof> guided_dofs() const override {
    return s_.grain_guided ? top_x_ : std::vector<Dof>{};
  }

  std::vector<std::pair<Dof, double>> nodal_forces(double F_per_m,
                                                   const std::vector<ContactPair>&) const override {
    std::vector<std::pair<Dof, double>> f;
    for (const Dof d : top_y_)
      f.emplace_back(d, -F_per_m / double(top_y_.size()));
    return f;
  }

  // The slave is a grain node above the block: pressed up by the block, its internal force is
  // positive; the grain's mesh starts its gap above the block, so touching means u_s = u_m.
  void measure(ContactPair& p, double f_slave, double u_slave, double u_master) const override {
    p.lambda = p.active ? f_slave : 0.0;
    p.gap = p.active ? 0.0 : u_slave - u_master;
  }

private:
  std::vector<Dof> top_x_, top_y_; // the grain top's dofs in x (all) and in y (not hanging)
};

} // namespace

std::unique_ptr<TopLoading> make_top_loading(const ProblemSetup& s) {
  switch (s.loading) {
  case Loading::patch:
    return std::make_unique<TractionPatch>(s);
  case Loading::punch:
    return std::make_unique<RigidPunch>(s);
  case Loading::grain:
    return std::make_unique<ElasticGrain>(s);
  }
  throw std::invalid_argument("unknown FEM loading kind");
}

} // namespace msdm::fem::detail
