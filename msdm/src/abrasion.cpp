#include "msdm/abrasion.hpp"

#include "msdm/absorbing_layer.hpp"
#include "msdm/microstructure.hpp"
#include "msdm/parallel.hpp"
#include "msdm/relaxation.hpp"
#include "msdm/wear.hpp"
#include "msdm/wheel_load.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace msdm {

namespace {

// splitmix64: a counter-based generator, so grain k's jitter depends on (seed, k) only.
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double unit_uniform(std::uint64_t seed, std::uint64_t stream) {
  return double(splitmix(seed * 0x100000001b3ULL + stream) >> 11) * 0x1.0p-53;
}

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

// Thesis code: depth (sites below the surface) above which the load acts, by bands of 1/12
// of the specimen width from the contact centre.
constexpr std::array<int, 6> kThesisDepthBands{8, 6, 4, 2, 1, 0};

} // namespace

Lattice build_g65_lattice(const G65Case& c) {
  // The specimen (nx x ny sites, its surface at y = (ny - 1) l0 and its
  // columns centred on x = 0) and, with an absorbing boundary, L more columns on each side and
  // L more rows below: the same matrix material, its outer edges fixed.
  // A periodic specimen has no sides: its layer, if any, is under it only.
  const int L = c.boundary == SpecimenBoundary::absorbing ? c.absorbing_layer_sites : 0;
  const bool periodic = c.sides == SpecimenSides::periodic;
  const int Lx = periodic ? 0 : L;
  BodyLayout specimen;
  specimen.body.name = "specimen";
  specimen.body.nx = c.nx + 2 * Lx;
  specimen.body.ny = c.ny + L;
  specimen.body.i0 = -0.5 * (c.nx - 1) - Lx; // contact centre at x = 0
  specimen.body.periodic_x = periodic;
  specimen.body.j0 = -double(L);
  specimen.phase.assign(specimen.body.size(), 0);
  std::vector<Material> phases{c.specimen, c.sand}; // phase 0 matrix, 1 sand, 2 particles
  if (c.reinforcement_fraction > 0.0) {
    // Particles in the specimen proper; the layer is matrix (it only carries waves away).
    const ParticleLayout layout = place_particles(c.nx, c.ny, c.reinforcement_sites,
                                                  c.reinforcement_fraction, microstructure_seed(c));
    for (int j = 0; j < c.ny; ++j)
      for (int i = 0; i < c.nx; ++i)
        if (layout.is_particle[std::size_t(j) * c.nx + i])
          specimen.phase[std::size_t(j + L) * specimen.body.nx + std::size_t(i + Lx)] = 2;
    phases.push_back(c.reinforcement);
  }
  // One grain body for every pass: each grain is a fresh copy of the same square (start_pass
  // restores it), so the lattice, and a step's cost, do not grow with the number of grains.
  BodyLayout grain;
  grain.body.name = "grain";
  grain.body.nx = grain.body.ny = c.grain_n;
  // Start: over the specimen's first free column, its bottom row one spacing above the surface
  // (touching, no force yet), so the wheel never presses it beside the specimen.
  grain.body.i0 = -0.5 * (c.nx - 1) + 1.0;
  grain.body.j0 = c.ny;
  grain.phase.assign(std::size_t(c.grain_n) * c.grain_n, 1);
  const std::vector<BodyLayout> layouts{specimen, grain};
  Lattice lat = build_lattice(c.lattice, phases, layouts);
  const Body& b = lat.bodies[AbrasionSim::kSpecimen];
  for (int j = 0; j < b.ny; ++j)
    for (int i = 0; i < b.nx; ++i)
      if (j == 0 || (!periodic && (i == 0 || i == b.nx - 1)))
        lat.fix[b.site(i, j)] = kFixXY;
  if (L > 0) {
    AbsorbingLayerShape shape;
    shape.sites = L;
    shape.sides = !periodic;
    add_absorbing_layer(lat, AbrasionSim::kSpecimen, shape);
  }
  for (std::size_t s = b.size(); s < lat.size(); ++s) { // the grain waits for its pass
    lat.active[s] = 0;
    lat.fix[s] = kFixXY;
  }
  return lat;
}

void check_g65_time_step(const G65Case& c) {
  const Lattice lat = build_g65_lattice(c);
  const StableStep limit = estimate_stable_step(lat, true);
  check_stable_step(limit, lat, {c.materials_file, 0});
  if (c.dt_s > 0.0)
    check_time_step(c.dt_s, limit, c.dt_location, "run.dt_s");
}

AbrasionSim::AbrasionSim(const G65Case& c) : c_(c), lat_(build_g65_lattice(c)), ff_(lat_) {
  limit_ = estimate_stable_step(lat_, true);
  check_stable_step(limit_, lat_, {c.materials_file, 0});
  if (c.dt_s > 0.0) {
    check_time_step(c.dt_s, limit_, c.dt_location, "run.dt_s");
    dt_ = c.dt_s * c.dt_factor;
  } else {
    dt_ = c.dt_safety * limit_.dt_critical_s * c.dt_factor;
  }
  hertz_ = wheel_contact(c);
  const Body& g = lat_.bodies[kGrain];
  for (int slot = 0; slot < lat_.nown(); ++slot)
    for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s) {
      const std::size_t bi = lat_.bond(s, slot);
      fresh_grain_.flags.push_back(lat_.bond_flags[bi]);
      fresh_grain_.rest_m.push_back(lat_.rest_m[bi]);
      fresh_grain_.alpha_m.push_back(lat_.alpha_m[bi]);
      fresh_grain_.coef.push_back(lat_.coef[bi]);
    }
  const double l0 = c.lattice.l0_m;
  surface_y_ = (c.ny - 1) * l0;
  // The pass ends when the wheel has carried the grain's leading column to the specimen's
  // fixed right column.
  const double path = (c.nx - 2.0 - c.grain_n) * l0;
  steps_estimate_ = std::size_t(std::ceil(path / (c.speed_m_s * dt_)));
}

double AbrasionSim::entry_ramp_m() const {
  // In spacings of lattice.spacing_m: a distance, so a refined lattice ramps over the same travel.
  return c_.entry_ramp_spacings * c_.lattice.l0_m * double(c_.refine);
}

double AbrasionSim::entry_offset_m(int pass) const {
  if (!(c_.entry_spread_spacings > 0.0))
    return 0.0;
  // A stream of its own (the jitter uses streams below 2^32, one per pass), so a spread leaves
  // every jitter as it was.
  const double u = unit_uniform(c_.seed, (std::uint64_t(1) << 32) + std::uint64_t(pass));
  return u * c_.entry_spread_spacings * c_.lattice.l0_m * double(c_.refine);
}

double AbrasionSim::grain_shift_m(int pass) const {
  // Periodic: anywhere along the period (the same stream as the jitter, which it replaces).
  const double u = unit_uniform(c_.seed, std::uint64_t(pass));
  if (c_.sides == SpecimenSides::periodic)
    return u * lat_.period_x_m;
  return c_.lattice.l0_m * u + entry_offset_m(pass);
}

int AbrasionSim::side_layer_columns() const {
  // The absorbing layers are as wide on both sides (none on a periodic specimen).
  return (lat_.bodies[kSpecimen].nx - c_.nx) / 2;
}

double AbrasionSim::load_position_m(double x_m) const {
  return c_.sides == SpecimenSides::periodic ? x_m - grain_shift_m(pass_) : x_m;
}

std::size_t AbrasionSim::pass_steps(int pass) const {
  std::size_t n = steps_estimate_;
  const double offset = entry_offset_m(pass);
  if (offset > 0.0) {
    const double path = (c_.nx - 2.0 - c_.grain_n) * c_.lattice.l0_m - offset;
    n = std::size_t(std::ceil(path / (c_.speed_m_s * dt_)));
  }
  return std::min(n, c_.max_steps_per_pass);
}

double AbrasionSim::wheel_force_N() const {
  double f = 0.0;
  for (const PointLoad& l : loads_)
    f -= l.fy_N;
  return f;
}

double AbrasionSim::specimen_width_m() const {
  return c_.nx * c_.lattice.l0_m;
}

double AbrasionSim::achieved_reinforcement_fraction() const {
  // Over the specimen proper: an absorbing layer (matrix only, beyond the sides and the bottom)
  // is not part of the composite the fraction describes.
  const Body& sp = lat_.bodies[kSpecimen];
  const int L = sp.ny - c_.ny, Lx = side_layer_columns();
  std::size_t n = 0, sites = 0;
  for (int j = L; j < sp.ny; ++j)
    for (int i = Lx; i < sp.nx - Lx; ++i) {
      n += lat_.phase[sp.site(i, j)] == 2 ? 1 : 0;
      ++sites;
    }
  return double(n) / double(sites);
}

double AbrasionSim::wave_speed_m_s() const {
  return std::sqrt(c_.specimen.E_Pa / (c_.specimen.rho_kg_m3 * c_.lattice.mass_scale));
}

double AbrasionSim::grain_load_N(double x_m) const {
  return msdm::grain_load_N(c_, hertz_, x_m);
}

void AbrasionSim::update_driven_row() {
  driven_.clear();
  const Body& g = lat_.bodies[grain_body()];
  for (int j = g.ny - 1; j >= 0 && driven_.empty(); --j)
    for (int i = 0; i < g.nx; ++i)
      if (lat_.active[g.site(i, j)])
        driven_.push_back(g.site(i, j));
}

bool AbrasionSim::apply_wheel() {
  loads_.clear();
  if (driven_.empty())
    return false;
  double xc = 0.0, yc = 0.0;
  for (std::size_t s : driven_) {
    xc += lat_.x[s];
    yc += lat_.y[s];
  }
  xc /= double(driven_.size());
  yc /= double(driven_.size());
  double F = grain_load_N(load_position_m(xc));
  // The specimen is a window of the contact, narrower than it: a grain enters it already deep
  // in the contact, so its load is raised over the first stretch of travel instead of being
  // switched on at once (docs/g65.md, "Grain entry and the time step").
  F *= entry_ramp_factor(double(step_in_pass_) * dt_ * c_.speed_m_s, entry_ramp_m());
  const double F_asked = F;
  if (c_.depth_limit == DepthLimit::surface && yc < surface_y_)
    F = 0.0;
  if (c_.depth_limit == DepthLimit::worn_surface) {
    const int L = side_layer_columns();
    if (yc < worn_surface_y(lat_, kSpecimen, L, L + c_.nx - 1, xc, hertz_.half_width_m))
      F = 0.0;
  }
  if (c_.depth_limit == DepthLimit::bands) {
    const double band_w = specimen_width_m() / 12.0;
    const std::size_t band = std::size_t(std::abs(xc) / band_w);
    const int depth = band < kThesisDepthBands.size() ? kThesisDepthBands[band] : 0;
    if (yc < surface_y_ - depth * c_.lattice.l0_m)
      F = 0.0;
  }
  // The wheel presses the grain's top surface: a grain that lost part of its top row carries
  // the pressure on what is left of it, not the whole grain's load on fewer sites.
  const double per_site = -F / double(c_.grain_n);
  for (std::size_t s : driven_)
    loads_.push_back({s, 0.0, per_site});
  return F_asked > 0.0 && F == 0.0;
}

double AbrasionSim::apply_drag() {
  const double V = c_.speed_m_s;
  if (c_.drive == GrainDrive::velocity_reset) {
    for (std::size_t s : driven_)
      lat_.vx[s] = V;
    return 0.0;
  }
  // Held: the step's horizontal force on the top row is the wheel's reaction, not an
  // acceleration, so the row advances by exactly V dt.
  auto hold = [&] {
    for (std::size_t s : driven_) {
      lat_.vx[s] = V;
      lat_.fx[s] = 0.0;
    }
    return 0.0;
  };
  if (c_.drive == GrainDrive::kinematic || driven_.empty())
    return hold();
  if (c_.drive == GrainDrive::guided) {
    const Body& g = lat_.bodies[grain_body()];
    for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s)
      if (lat_.active[s]) {
        lat_.vx[s] = V;
        lat_.fx[s] = 0.0;
      }
    return 0.0;
  }
  if (c_.drive == GrainDrive::friction_row)
    return apply_row_friction();
  // Friction: a row moving with the wheel (every site exactly at V) stays held while the force
  // that takes, -R, is within the friction limit; otherwise it slides, the rubber pulling it
  // towards the wheel's speed with the sliding force mu N, shared among its sites.
  bool with_wheel = true;
  double R = 0.0, v = 0.0;
  for (std::size_t s : driven_) {
    with_wheel = with_wheel && lat_.vx[s] == V;
    R += lat_.fx[s];
    v += lat_.vx[s];
  }
  v /= double(driven_.size());
  const double limit = c_.drag_friction * wheel_force_N();
  if (with_wheel && std::abs(R) <= limit)
    return hold();
  const double towards = with_wheel ? (R < 0.0 ? 1.0 : -1.0) : (v < V ? 1.0 : -1.0);
  for (std::size_t s : driven_)
    lat_.fx[s] += towards * limit / double(driven_.size());
  return towards;
}

double AbrasionSim::apply_row_friction() {
  // The rubber grips the row as a whole: its mass-weighted velocity and force, and the share of
  // a force that gives every site the same acceleration (m_i / M), so a grip changes the row's
  // motion as a whole and leaves the sites' motion relative to one another to the grain.
  const double V = c_.speed_m_s;
  double M = 0.0, P = 0.0, R = 0.0;
  for (std::size_t s : driven_) {
    M += lat_.mass[s];
    P += lat_.mass[s] * lat_.vx[s];
    R += lat_.fx[s];
  }
  const double v = P / M;
  // Held rows move at V to rounding; a slip changes a row's speed by far more in one step.
  const bool with_wheel = std::abs(v - V) <= 1e-9 * V;
  const double limit = c_.drag_friction * wheel_force_N();
  if (with_wheel && std::abs(R) <= limit) {
    for (std::size_t s : driven_) {
      lat_.vx[s] += V - v;
      lat_.fx[s] -= R * lat_.mass[s] / M;
    }
    return 0.0;
  }
  const double towards = with_wheel ? (R < 0.0 ? 1.0 : -1.0) : (v < V ? 1.0 : -1.0);
  for (std::size_t s : driven_)
    lat_.fx[s] += towards * limit * lat_.mass[s] / M;
  return towards;
}

void AbrasionSim::watch_grain(bool some_bond_broke) {
  const Body& g = lat_.bodies[grain_body()];
  if (some_bond_broke && std::isnan(current_.sand_first_break_spacings)) {
    bool broke = false;
    for (std::size_t s = g.first_site; s < g.first_site + g.size() && !broke; ++s)
      for (int slot = 0; slot < lat_.nown(); ++slot)
        broke = broke || (lat_.bond_flags[lat_.bond(s, slot)] & kBondBroken) != 0;
    if (broke)
      current_.sand_first_break_spacings =
          double(step_in_pass_ + 1) * dt_ * c_.speed_m_s / c_.lattice.l0_m;
  }
  // The rows start above one another (same reference x, the same jitter), so the lean is the
  // difference of their mean positions.
  double top = 0.0, bottom = 0.0;
  for (int i = 0; i < g.nx; ++i) {
    const std::size_t t = g.site(i, g.ny - 1), b = g.site(i, 0);
    if (!lat_.active[t] || !lat_.active[b])
      return;
    top += lat_.x[t];
    bottom += lat_.x[b];
  }
  const double lean = std::abs(top - bottom) / double(g.nx) / c_.lattice.l0_m;
  current_.grain_max_lean_spacings = std::max(current_.grain_max_lean_spacings, lean);
}

void AbrasionSim::end_slip(double towards) {
  // A sliding row that has reached the wheel's speed during the step moves with it again (the
  // row drag: its centre of mass does, its sites keep their relative motion).
  const bool row = c_.drive == GrainDrive::friction_row;
  double v = 0.0, M = 0.0;
  for (std::size_t s : driven_) {
    const double m = row ? lat_.mass[s] : 1.0;
    v += m * lat_.vx[s];
    M += m;
  }
  v /= M;
  if ((towards > 0.0 && v >= c_.speed_m_s) || (towards < 0.0 && v <= c_.speed_m_s))
    for (std::size_t s : driven_)
      lat_.vx[s] = row ? lat_.vx[s] + (c_.speed_m_s - v) : c_.speed_m_s;
}

double AbrasionSim::start_lift_m() const {
  // Each grain site must be at least l0 (the contact range) from every active specimen site:
  // over a specimen site dx away along x (its nearest image) that is a height of
  // sqrt(l0^2 - dx^2) above it. Below a thousandth of a spacing is rounding of the touching
  // start over an intact surface, not an overlap.
  const Body& g = lat_.bodies[grain_body()];
  const Body& sp = lat_.bodies[kSpecimen];
  const double l0 = c_.lattice.l0_m;
  double lift = 0.0;
  for (std::size_t p = g.first_site; p < g.first_site + g.size(); ++p)
    for (std::size_t q = sp.first_site; q < sp.first_site + sp.size(); ++q) {
      if (!lat_.active[q])
        continue;
      const double dx = lat_.nearest_image_dx(lat_.x[p] - lat_.x[q]);
      if (std::abs(dx) >= l0)
        continue;
      lift = std::max(lift, lat_.y[q] + std::sqrt(l0 * l0 - dx * dx) - lat_.y[p]);
    }
  return lift > 1e-3 * l0 ? lift : 0.0;
}

void AbrasionSim::start_pass() {
  const Body& g = lat_.bodies[grain_body()];
  // Seeded jitter of where the grain enters, up to one spacing along the path, so seeds sample
  // different grain-lattice registrations, plus the entry spread's offset, if any. No gap in
  // height: a grain dropped from any height under the full load would hit the specimen at speed.
  const double jx = grain_shift_m(pass_);
  // A new grain: the last one's broken bonds and plastic strain are not this one's.
  std::size_t k = 0;
  for (int slot = 0; slot < lat_.nown(); ++slot)
    for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s, ++k) {
      const std::size_t bi = lat_.bond(s, slot);
      lat_.bond_flags[bi] = fresh_grain_.flags[k];
      lat_.rest_m[bi] = fresh_grain_.rest_m[k];
      lat_.alpha_m[bi] = fresh_grain_.alpha_m[k];
      lat_.coef[bi] = fresh_grain_.coef[k];
    }
  for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s) {
    lat_.x[s] = lat_.X[s] + jx;
    lat_.y[s] = lat_.Y[s];
  }
  // Never inside the specimen: where earlier passes raised its surface (a groove's ridge, a
  // pile-up) the grain is lifted until no site of it is within contact range of a specimen
  // site, so it starts touching, not overlapping (an overlap is a blow of k times the overlap
  // at once: on the first periodic runs it broke 15-25 of 240 grains at zero travel).
  // The thesis presets place their grains as the thesis did.
  const double lift = c_.preset == Preset::physical ? start_lift_m() : 0.0;
  for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s) {
    lat_.active[s] = 1;
    lat_.fix[s] = 0;
    lat_.y[s] += lift;
    lat_.vx[s] = c_.speed_m_s;
    lat_.vy[s] = 0.0;
  }
  current_ = {};
  current_.start_lift_spacings = lift / c_.lattice.l0_m;
  step_in_pass_ = 0;
  in_pass_ = true;
  update_driven_row();
  apply_wheel();
  ff_.invalidate_contacts();
  ff_.evaluate(lat_, loads_);
}

void AbrasionSim::check_finite() const {
  // One sum over the state: a NaN or an infinity anywhere makes it non-finite, and only then is
  // the culprit looked for (a wear count of a NaN state would be a wrong answer with exit 0).
  double sum = 0.0;
  for (std::size_t p = 0; p < lat_.size(); ++p)
    sum += lat_.x[p] + lat_.y[p] + lat_.vx[p] + lat_.vy[p];
  if (!std::isfinite(sum)) {
    std::string where = first_non_finite(lat_);
    throw std::runtime_error(fmt::format(
        "the state is not finite at pass {}, step {} of the pass: {}; the run is stopped "
        "(a time step above the stable limit, or a material far outside its range?)",
        pass_ + 1, step_in_pass_, where.empty() ? std::string("(position or velocity)") : where));
  }
}

void AbrasionSim::wear_check() {
  bool removed = false;
  const Body& sp = lat_.bodies[kSpecimen];
  const double l0 = c_.lattice.l0_m;
  if (c_.remove_above_surface) {
    std::vector<std::size_t> up;
    for (std::size_t s = sp.first_site; s < sp.first_site + sp.size(); ++s)
      if (lat_.active[s] && lat_.y[s] > surface_y_ + 0.5 * l0)
        up.push_back(s);
    current_.above_surface_sites += up.size();
    remove_sites(lat_, up);
    removed = removed || !up.empty();
  }
  const std::vector<std::size_t> iso = isolated_sites(lat_, kSpecimen);
  const std::vector<std::size_t> worn =
      c_.wear_count == WearCount::clusters ? detached_from_anchors(lat_, kSpecimen) : iso;
  current_.worn_sites += worn.size();
  current_.worn_isolated_sites += iso.size();
  // Columns from the specimen's entry edge.
  const int layer = side_layer_columns();
  for (std::size_t s : worn) {
    const int k = int(s - sp.first_site);
    worn_since_report_.push_back(
        {pass_ + 1, total_steps_, k % sp.nx - layer, sp.ny - 1 - k / sp.nx});
  }
  remove_sites(lat_, worn);
  removed = removed || !worn.empty();

  // Sand: keep the grain's largest piece (ties: the one with the lowest site).
  std::size_t count = 0;
  const std::vector<std::int32_t> label = label_components(lat_, grain_body(), count);
  if (count > 1) {
    std::vector<std::size_t> size(count, 0);
    for (std::int32_t l : label)
      if (l >= 0)
        ++size[std::size_t(l)];
    const std::size_t main = std::size_t(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<std::size_t> lost;
    const Body& g = lat_.bodies[grain_body()];
    for (std::size_t k = 0; k < label.size(); ++k)
      if (label[k] >= 0 && std::size_t(label[k]) != main)
        lost.push_back(g.first_site + k);
    current_.sand_lost_sites += lost.size();
    remove_sites(lat_, lost);
    removed = true;
  }
  if (removed) {
    ff_.invalidate_contacts();
    update_driven_row();
  }

  // How far from quasi-static: kinetic against elastic energy of the specimen.
  last_ke_J_ = kinetic_energy(lat_, sp.first_site, sp.size());
  last_ie_J_ = bond_energy(lat_, sp.first_site, sp.size());
  current_.ke_sum_J += last_ke_J_;
  current_.ie_sum_J += last_ie_J_;
}

void AbrasionSim::report_worn(const AbrasionCallbacks& cb) {
  if (cb.worn)
    for (const WornSite& w : worn_since_report_)
      cb.worn(w);
  worn_since_report_.clear();
}

void AbrasionSim::end_pass() {
  wear_check();
  const Body& g = lat_.bodies[grain_body()];
  current_.steps = step_in_pass_;
  current_.sand_damage_pct = 100.0 * double(current_.sand_lost_sites) / double(g.size());
  std::vector<std::size_t> rest;
  for (std::size_t s = g.first_site; s < g.first_site + g.size(); ++s)
    if (lat_.active[s])
      rest.push_back(s);
  if (!rest.empty()) {
    // From the centre of what is left of the grain where it started to where it is now.
    double moved = 0.0;
    for (std::size_t s : rest)
      moved += lat_.x[s] - lat_.X[s];
    current_.grain_travel_spacings =
        (moved / double(rest.size()) - grain_shift_m(pass_)) / c_.lattice.l0_m;
  }
  remove_sites(lat_, rest); // the grain leaves with the wheel
  passes_.push_back(current_);
  ++pass_;
  in_pass_ = false;
  driven_.clear();
  loads_.clear();
  ff_.invalidate_contacts();
}

bool AbrasionSim::run(const AbrasionCallbacks& cb) {
  SymplecticEuler integrator(dt_);
  // The wheel carries the grain across the specimen in this many steps; a grain held back by
  // the specimen is released when the wheel has passed (it never waits for the grain).
  const std::size_t frame_every =
      std::max<std::size_t>(1, steps_estimate_ / std::size_t(c_.frames_per_pass));
  while (pass_ < c_.grains) {
    if (!in_pass_) {
      start_pass();
      if (cb.frame && pass_ + 1 == c_.movie_pass)
        cb.frame(pass_ + 1, 0, 0.0);
    }
    // This pass's budget, once per pass (also after a resume mid-pass): pass_ changes only at
    // end_pass, which ends this loop.
    const std::size_t budget = pass_steps(pass_);
    while (in_pass_) {
      if (cb.stop && cb.stop->load())
        return false;
      if (apply_wheel())
        ++current_.unloaded_steps;
      const double slip = apply_drag();
      const ForceStats st = integrator.step(lat_, ff_, loads_);
      if (slip != 0.0)
        end_slip(slip);
      current_.broken_bonds += st.newly_broken;
      current_.max_contacts = std::max(current_.max_contacts, st.contacts);
      watch_grain(st.newly_broken > 0);
      ++step_in_pass_;
      ++total_steps_;
      if (step_in_pass_ % std::size_t(c_.wear_interval_steps) == 0) {
        check_finite();
        wear_check();
        if (cb.history) {
          HistoryRow h;
          h.pass = pass_ + 1;
          h.step_in_pass = step_in_pass_;
          h.step = total_steps_;
          h.time_s = double(total_steps_) * dt_;
          h.kinetic_J = last_ke_J_;
          h.internal_J = last_ie_J_;
          h.worn_sites = current_.worn_sites;
          for (const PassResult& p : passes_)
            h.worn_sites += p.worn_sites;
          h.sand_lost_sites = current_.sand_lost_sites;
          h.broken_bonds = current_.broken_bonds;
          cb.history(h);
        }
      }
      const int pass_no = pass_ + 1;
      const bool movie = cb.frame && pass_no == c_.movie_pass;
      if (driven_.empty() || step_in_pass_ >= budget) {
        end_pass();
        if (movie)
          cb.frame(pass_no, step_in_pass_, double(step_in_pass_) * dt_);
      } else if (movie && step_in_pass_ % frame_every == 0) {
        cb.frame(pass_no, step_in_pass_, double(step_in_pass_) * dt_);
      }
      report_worn(cb); // before a checkpoint, which does not hold them
      if (cb.progress && total_steps_ % 1000 == 0)
        cb.progress(pass_no, step_in_pass_, steps_estimate_);
      if (cb.checkpoint && c_.checkpoint_every > 0 &&
          total_steps_ % std::size_t(c_.checkpoint_every) == 0)
        cb.checkpoint();
    }
  }
  return true;
}

AbrasionTotals AbrasionSim::totals() const {
  AbrasionTotals t;
  double ke = 0.0, ie = 0.0;
  for (const PassResult& p : passes_) {
    t.worn_sites += p.worn_sites;
    t.worn_isolated_sites += p.worn_isolated_sites;
    t.above_surface_sites += p.above_surface_sites;
    t.mean_sand_damage_pct += p.sand_damage_pct / double(passes_.size());
    t.steps += p.steps;
    ke += p.ke_sum_J;
    ie += p.ie_sum_J;
  }
  t.ke_ie_ratio = ie > 0.0 ? ke / ie : 0.0;
  // Bonds of the specimen that failed (not those cut when a worn piece was removed), by kind.
  const Body& sp = lat_.bodies[kSpecimen];
  const int nown = lat_.nown(), ndir = lat_.ndir();
  for (std::size_t p = sp.first_site; p < sp.first_site + sp.size(); ++p)
    for (int slot = 0; slot < nown; ++slot) {
      const std::uint8_t f = lat_.bond_flags[lat_.bond(p, slot)];
      if (!(f & kBondPresent) || !(f & kBondBroken) || (f & kBondRemoved))
        continue;
      const std::size_t q = std::size_t(lat_.neighbour[p * ndir + kSlotDirection[slot]]);
      const bool pp = lat_.phase[p] == 2, qp = lat_.phase[q] == 2;
      (pp && qp   ? t.failed_particle_bonds
       : pp || qp ? t.failed_interface_bonds
                  : t.failed_matrix_bonds) += 1;
    }
  const double l0 = c_.lattice.l0_m, tt = c_.lattice.t_m;
  const double site_volume = c_.preset == Preset::thesis ? 1.0 : l0 * l0 * tt * 1e9; // mm^3
  t.volume_loss_mm3 = double(t.worn_sites) * site_volume;
  return t;
}

// ---- checkpoints ----

namespace {

class Writer {
public:
  template <class T> void pod(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T> void vec(const std::vector<T>& v) {
    pod(std::uint64_t(v.size()));
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string bytes;
};

class Reader {
public:
  Reader(const std::string& b, std::size_t pos, std::size_t end) : b_(b), pos_(pos), end_(end) {}
  template <class T> bool pod(T& v) {
    if (end_ - pos_ < sizeof v)
      return false;
    std::memcpy(&v, b_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return true;
  }
  template <class T> bool vec(std::vector<T>& v, std::size_t expected) {
    std::uint64_t n = 0;
    if (!pod(n) || n != expected || (end_ - pos_) / sizeof(T) < n)
      return false;
    v.resize(n);
    std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return true;
  }
  bool at_end() const { return pos_ == end_; }

private:
  const std::string& b_;
  std::size_t pos_, end_;
};

// Format 2 (2026-12-24): a pass's record holds the grain's first break and lean. 3: one grain
// body. 4 (2026-12-25): and the grain's travel and its unloaded steps. 5: and its start lift.
constexpr char kMagic[8] = {'M', 'S', 'D', 'M', 'C', 'K', 'P', '5'};

} // namespace

std::uint64_t AbrasionSim::fingerprint() const {
  // Everything that shapes the trajectory: the whole resolved case (sweep values applied, every
  // material property, the microstructure) and the time step chosen from it. All but the number
  // of grains: pass k does not depend on how many follow it, so a checkpoint (a finished run's
  // final state too) continues into a case that asks more.
  G65Case c = c_;
  c.grains = 0;
  const std::string text = canonical_case_text(c) + fmt::format("|chosen_dt={:a}", dt_);
  return fnv1a(text.data(), text.size());
}

std::string AbrasionSim::checkpoint_bytes() const {
  Writer w;
  w.bytes.append(kMagic, sizeof kMagic);
  w.pod(fingerprint());
  const std::size_t payload_begin = w.bytes.size();
  w.vec(lat_.x), w.vec(lat_.y), w.vec(lat_.vx), w.vec(lat_.vy), w.vec(lat_.fx), w.vec(lat_.fy);
  w.vec(lat_.fix), w.vec(lat_.active), w.vec(lat_.bond_flags), w.vec(lat_.rest_m);
  w.vec(lat_.alpha_m), w.vec(lat_.coef);
  w.pod(std::int32_t(pass_)), w.pod(std::uint8_t(in_pass_));
  w.pod(std::uint64_t(step_in_pass_)), w.pod(std::uint64_t(total_steps_));
  std::vector<std::uint64_t> driven(driven_.begin(), driven_.end());
  w.vec(driven);
  std::vector<PassResult> all = passes_;
  all.push_back(current_);
  w.vec(all);
  const std::uint64_t sum = fnv1a(w.bytes.data() + payload_begin, w.bytes.size() - payload_begin);
  w.pod(sum);
  return w.bytes;
}

void AbrasionSim::restore_checkpoint(const std::string& bytes, const std::string& source) {
  auto refuse = [&](const std::string& why) {
    throw InputError({source, 0}, "--resume", "\"" + source + "\"", why);
  };
  const std::size_t head = sizeof kMagic + sizeof(std::uint64_t);
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kMagic, 7) == 0 && bytes[7] != kMagic[7])
    refuse(fmt::format("an msdm checkpoint of format {}, this msdm reads format {} (the state it "
                       "holds changed); delete it to start the run afresh",
                       bytes[7], kMagic[7]));
  if (bytes.size() < head + sizeof(std::uint64_t) || std::memcmp(bytes.data(), kMagic, 8) != 0)
    refuse("not an msdm checkpoint (bad header); delete it to start the run afresh");
  std::uint64_t fp = 0, sum = 0;
  std::memcpy(&fp, bytes.data() + 8, 8);
  std::memcpy(&sum, bytes.data() + bytes.size() - 8, 8);
  if (fp != fingerprint())
    refuse(fmt::format("written for a different case or time step (fingerprint {:016x}, this "
                       "case {:016x}); delete it or resume with the case that wrote it",
                       fp, fingerprint()));
  if (fnv1a(bytes.data() + head, bytes.size() - head - 8) != sum)
    refuse("checksum mismatch: the checkpoint is damaged (truncated or altered)");
  Reader r(bytes, head, bytes.size() - 8);
  const std::size_t n = lat_.size(), nb = lat_.rest_m.size();
  Lattice L = lat_;
  std::int32_t pass = 0;
  std::uint8_t in_pass = 0;
  std::uint64_t sip = 0, tot = 0;
  std::vector<std::uint64_t> driven;
  std::vector<PassResult> all;
  std::uint64_t npass = 0;
  bool ok = r.vec(L.x, n) && r.vec(L.y, n) && r.vec(L.vx, n) && r.vec(L.vy, n) && r.vec(L.fx, n) &&
            r.vec(L.fy, n) && r.vec(L.fix, n) && r.vec(L.active, n) && r.vec(L.bond_flags, nb) &&
            r.vec(L.rest_m, nb) && r.vec(L.alpha_m, nb) && r.vec(L.coef, nb) && r.pod(pass) &&
            r.pod(in_pass) && r.pod(sip) && r.pod(tot);
  if (ok) {
    Reader peek = r;
    std::uint64_t nd = 0;
    ok = peek.pod(nd) && nd <= n && r.vec(driven, nd);
  }
  if (ok && pass > c_.grains)
    refuse(fmt::format("it holds {} finished passes and this case asks {} grains: a run is "
                       "continued, never cut",
                       pass, c_.grains));
  if (ok) {
    Reader peek = r;
    ok = peek.pod(npass) && pass >= 0 && npass == std::uint64_t(pass) + 1 && r.vec(all, npass) &&
         r.at_end();
  }
  if (!ok)
    refuse("its contents do not match this lattice (sizes or counters); delete it");
  lat_ = std::move(L);
  pass_ = pass;
  in_pass_ = in_pass != 0;
  step_in_pass_ = sip;
  total_steps_ = tot;
  driven_.assign(driven.begin(), driven.end());
  current_ = all.back();
  all.pop_back();
  passes_ = std::move(all);
  ff_.invalidate_contacts();
}

} // namespace msdm
