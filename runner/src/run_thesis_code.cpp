#include "run_thesis_code.hpp"

#include "msdm/lattice.hpp"
#include "msdm/strain.hpp"
#include "msdm/thesis_code.hpp"
#include "msdm/version.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"
#include "summary_json.hpp"

#include <cmath>
#include <fmt/format.h>

namespace msdm::runner {

namespace fs = std::filesystem;
using R = ThesisCodeReplica;

namespace {

// The replica's state drawn on the engine's lattice, for the VTK writers only: the specimen
// (body 0, site (i, j) of the program at x = i, y = 58 - j) and one 3 x 3 body per particle.
// A bond is drawn broken once either of its copies is (as the cluster count reads it); a site the
// program deleted for rising above the surface keeps its place with phase "deleted (above
// surface)".
class ReplicaView {
public:
  ReplicaView(const G65Case& c, int qq) {
    LatticeSpec spec;
    spec.stencil = Stencil::von_neumann;
    spec.l0_m = 1.0;
    spec.t_m = 1.0;
    Material deleted = c.sand;
    deleted.name = "deleted (above surface)";
    Material metal = c.specimen;
    std::vector<BodyLayout> layouts;
    BodyLayout s;
    s.body = {"specimen", R::NXm, R::NYm, 0, 1.0, 1.0, true};
    s.phase.assign(s.body.size(), 0);
    layouts.push_back(s);
    for (int p = 1; p <= c.thesis_code.particles; ++p) {
      BodyLayout g;
      g.body = {fmt::format("particle {}", p), R::NXs, R::NYs, 0, double(qq), 58.0, true};
      g.phase.assign(g.body.size(), 2);
      layouts.push_back(g);
    }
    lat_ = build_lattice(spec, {metal, deleted, c.sand}, layouts);
  }

  const Lattice& update(const R& r) {
    const Body& b = lat_.bodies[0];
    for (int i = 1; i <= R::NXm; ++i)
      for (int j = 1; j <= R::NYm; ++j) {
        const std::size_t p = b.site(i - 1, R::NYm - j);
        const bool gone = r.metal_deleted(i, j);
        lat_.phase[p] = gone ? 1 : 0;
        lat_.x[p] = gone ? lat_.X[p] : r.metal_position(i, j).x;
        lat_.y[p] = gone ? lat_.Y[p] : r.metal_position(i, j).y;
        lat_.vx[p] = gone ? 0.0 : r.metal_velocity(i, j).x;
        lat_.vy[p] = gone ? 0.0 : r.metal_velocity(i, j).y;
        // Owned slot 0 is +x (copy x1, partner x2 of (i+1, j)), slot 1 is +y (copy y1, partner
        // y2 of (i, j-1)).
        set_bond(p, 0, i < R::NXm, r, i, j, R::x1, i + 1, j, R::x2);
        set_bond(p, 1, j > 1, r, i, j, R::y1, i, j - 1, R::y2);
      }
    for (int q = 1; q <= r.particles(); ++q) {
      const Body& g = lat_.bodies[std::size_t(q)];
      for (int i = 1; i <= R::NXs; ++i)
        for (int j = 1; j <= R::NYs; ++j) {
          const std::size_t p = g.site(i - 1, R::NYs - j);
          const R::Vec& v = r.sand_position(q, i, j);
          const bool finite = std::isfinite(v.x) && std::isfinite(v.y);
          lat_.active[p] = finite ? 1 : 0; // a NaN site (past the exit, section 11) leaves
          lat_.x[p] = finite ? v.x : lat_.X[p];
          lat_.y[p] = finite ? v.y : lat_.Y[p];
          lat_.vx[p] = lat_.vy[p] = 0.0;
        }
    }
    return lat_;
  }

private:
  void set_bond(std::size_t p, int slot, bool present, const R& r, int i, int j, R::Copy c, int ni,
                int nj, R::Copy pc) {
    const std::size_t b = lat_.bond(p, slot);
    if (!present)
      return;
    const bool removed = r.metal_deleted(i, j) || r.metal_deleted(ni, nj);
    const bool broken = r.metal_copy(i, j, c).flag == 0 || r.metal_copy(ni, nj, pc).flag == 0;
    lat_.bond_flags[b] = std::uint8_t(kBondPresent | (broken || removed ? kBondBroken : 0) |
                                      (removed ? kBondRemoved : 0));
    lat_.alpha_m[b] = r.metal_copy(i, j, c).L0 - 1.0; // the copy's rest-length growth
    lat_.coef[b] = 0.0;
  }
  Lattice lat_;
};

json switches_json(const ThesisCodeSwitches& s) {
  json j = json::object();
  const std::vector<SwitchInfo>& info = thesis_code_switch_info();
  for (std::size_t k = 0; k < info.size(); ++k)
    j[info[k].key] = switch_value(s, k);
  j["Q6_threshold"] = s.q6_threshold;
  j["particles"] = s.particles;
  j["all_literal"] = s.all_literal();
  return j;
}

} // namespace

ReplicaRun run_thesis_code(const SweepRun& run, const fs::path& dir) {
  const auto t0 = Clock::now();
  const G65Case& c = run.c;
  const Material& m = c.specimen;
  const ThesisCodeInput in =
      thesis_code_input(m.E_Pa, m.sigma_y_Pa, m.sigma_T_Pa, m.eps_f, m.rho_kg_m3);
  R replica(in, c.relative_load, c.thesis_code);
  fs::create_directories(dir);
  ReplicaView view(c, replica.qq());

  // The movie: frames at equal numbers of sand steps over the expected run length (the last
  // particle crosses 2 ad + 1 columns at 0.02 per step, plus its release delay).
  std::vector<std::pair<double, std::string>> frames;
  const long expected = long((2 * replica.ad() + 2) / 0.02) + c.thesis_code.particles;
  const long every = std::max(1L, expected / std::max(1, c.frames_per_pass - 1));
  auto frame = [&] {
    const std::string name = fmt::format("movie/step_{:08d}.vtu", replica.sand_steps());
    reports::write_frame_vtu(dir / name, view.update(replica));
    frames.emplace_back(double(replica.sand_steps()) / 400.0, name);
  };
  if (c.movie_pass > 0) {
    fs::create_directories(dir / "movie");
    frame();
  }
  constexpr long kMaxSteps = 1000000;
  while (replica.sand_step()) {
    if (c.movie_pass > 0 && replica.sand_steps() % every == 0)
      frame();
    if (replica.sand_steps() >= kMaxSteps)
      break;
  }
  const ThesisCodeResult res = replica.result();
  if (c.movie_pass > 0) {
    frame();
    reports::write_pvd(dir / "run.pvd", frames);
  }
  const Lattice& lat = view.update(replica);
  // The strains of the final state; NaN where the bonds left cannot carry one (worn away,
  // failed around a site, or a square with a broken edge).
  reports::write_lattice_vtu(dir / "final.vtu", lat, site_volumetric_strain(lat),
                             cell_volumetric_strain(lat));

  // Sand damage as elsewhere: sites of each particle with every copy broken, in per cent.
  double damage = 0.0;
  std::size_t broken_bonds = 0;
  for (int p = 1; p <= replica.particles(); ++p) {
    int lost = 0;
    for (int i = 1; i <= R::NXs; ++i)
      for (int j = 1; j <= R::NYs; ++j) {
        bool bare = true;
        for (int k = 0; k < 4; ++k)
          bare = bare && replica.sand_flag(p, i, j, R::Copy(k)) == 0;
        lost += bare ? 1 : 0;
      }
    damage += 100.0 * lost / (R::NXs * R::NYs);
  }
  damage /= replica.particles();
  for (std::size_t b = 0; b < lat.bond_flags.size(); ++b)
    broken_bonds += (lat.bond_flags[b] & kBondBroken) && !(lat.bond_flags[b] & kBondRemoved);

  ReplicaRun out;
  out.seconds = seconds_since(t0);
  RunRecord& r = out.record = record_of_case(run);
  r.calibration.units = "the program's: l0 = 1, moduli / 100 GPa, dt = 1/400";
  r.calibration.input_line = in.text;
  r.calibration.note = "a replica of the thesis's program (shared/spec/thesis_code.md)";
  r.thesis_code = {{"input_line", in.text},
                   {"Eem", in.Eem},
                   {"Epm", in.Epm},
                   {"Km", in.Km},
                   {"Kmf", in.Kmf},
                   {"Ro", in.Ro},
                   {"relative_load", c.relative_load},
                   {"ad", replica.ad()},
                   {"qq", replica.qq()},
                   {"qq1", replica.qq1()},
                   {"peak_load", replica.peak_load()},
                   {"switches", switches_json(c.thesis_code)},
                   {"ed", res.ed},
                   {"kk", res.kk},
                   {"sand_steps", res.sand_steps},
                   {"metal_substeps", res.metal_substeps},
                   {"particles_released", res.particles_released},
                   {"t", res.t},
                   {"end", res.end},
                   {"isolated_sites_whole_specimen", res.isolated_whole},
                   {"cluster_sites", res.cluster_sites}};
  r.lattice.stencil = Stencil::von_neumann;
  r.lattice.spacing_m = 1.0;
  r.lattice.specimen_sites = {R::NXm, R::NYm};
  r.lattice.grain_sites = 3;
  r.lattice.grains = replica.particles();
  r.wheel.relative_load = c.relative_load;
  r.wheel.speed_m_s = 8.0;
  r.time.dt_s = 1.0 / 400.0;
  r.time.steps = std::size_t(res.sand_steps);
  // The replica computes no energies; the engine's diagnostics do not apply.
  r.diagnostics = {std::nan(""), std::nan(""), std::nan("")};
  r.wear.count = "ed (the program's count, switch Q5)";
  r.wear.worn_sites = std::size_t(res.ed);
  r.wear.worn_isolated_sites = std::size_t(res.isolated_whole);
  r.wear.above_surface_sites = std::size_t(res.kk);
  r.wear.cluster_sites = std::size_t(res.cluster_sites);
  r.wear.volume_loss_mm3 = double(res.ed);
  r.wear.volume_unit = "sites (the program's ed)";
  r.wear.mean_sand_damage_pct = damage;
  r.wear.failed_matrix = broken_bonds;
  r.seed = 0;
  r.total_s = out.seconds;
  r.files = {"summary.json", "final.vtu", "resolved_case.txt"};
  if (c.movie_pass > 0) {
    r.files.push_back("run.pvd");
    r.files.push_back("movie/");
  }
  write_run_record(dir, r);
  return out;
}

} // namespace msdm::runner
