#include "msdm_runner/run_g65.hpp"
#include "msdm_runner/run_record.hpp"
#include "msdm_runner/sweep_table.hpp"

#include "msdm/wear_rate.hpp"

#include "msdm/abrasion.hpp"
#include "msdm/parallel.hpp"
#include "msdm/version.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/frame_vtu.hpp"
#include "msdm_reports/lattice_vtu.hpp"
#include "msdm_reports/output_folder.hpp"
#include "read_text.hpp"
#include "run_log.hpp"
#include "run_tables.hpp"
#include "run_thesis_code.hpp"
#include "summary_json.hpp"
#include "terminal_progress.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <mpi.h>
#include <mutex>
#include <omp.h>
#include <sstream>
#include <thread>

namespace msdm::runner {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

// The resolved case a run folder was written for, one canonical field per line: a finished run
// or a checkpoint is reused only for the case that wrote it (issue 19 #2).
constexpr const char* kCaseRecord = "resolved_case.txt";
// The wall time of the invocations that led to checkpoint.bin, written beside it each time, so
// a resumed or extended run's summary gives the whole run's time and not its last piece's.
constexpr const char* kWallRecord = "checkpoint_wall_s.txt";

std::string case_record(const G65Case& c) {
  std::string s = canonical_case_text(c);
  std::replace(s.begin(), s.end(), '|', '\n');
  return s + "\n";
}

std::map<std::string, std::string> record_fields(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const std::size_t eq = line.find('=');
    m[line.substr(0, eq)] = eq == std::string::npos ? "" : line.substr(eq + 1);
  }
  return m;
}

// What 'dir' holds for this case under --resume: nothing to reuse, a finished run of this very
// case (skipped), a run to continue (an unfinished one, or a finished one the case asks more
// grains of: pass k does not depend on how many grains follow it, so the final state a finished
// run keeps continues it), or results another case wrote (why: the reason).
struct Reuse {
  enum Kind { none, finished, resume, refused } kind = none;
  std::string why;
};

Reuse check_reuse(const fs::path& dir, const G65Case& c) {
  const bool finished = fs::exists(dir / "summary.json");
  const bool state = fs::exists(dir / "checkpoint.bin");
  if (!finished && !state)
    return {};
  const char* found = finished ? "summary.json" : "checkpoint.bin";
  const fs::path rec = dir / kCaseRecord;
  if (!fs::is_regular_file(rec))
    return {Reuse::refused, (dir / found).string() + " has no " + kCaseRecord +
                                " beside it (written by an older msdm): which case wrote it is "
                                "unknown"};
  const std::string old_text = read_text(rec);
  const std::string new_text = case_record(c);
  if (old_text == new_text)
    return {finished ? Reuse::finished : Reuse::resume, {}};
  const auto a = record_fields(old_text), b = record_fields(new_text);
  std::vector<std::string> differ;
  for (const auto& [k, v] : b)
    if (!a.count(k) || a.at(k) != v)
      differ.push_back(k);
  for (const auto& [k, v] : a)
    if (!b.count(k))
      differ.push_back(k);
  if (differ == std::vector<std::string>{"grains"}) {
    const long had = std::atol(a.at("grains").c_str());
    if (had > c.grains)
      return {Reuse::refused,
              fmt::format("{} holds a run of {} grains and the case asks {}: a run is extended, "
                          "never cut (ask {} or more, or use another --out)",
                          dir.string(), had, c.grains, had)};
    if (!state)
      return {Reuse::refused,
              fmt::format("{} holds a finished run of {} grains without its final state "
                          "(checkpoint.bin: the thesis-code replica and runs finished before "
                          "2026-12-25 keep none), so it cannot be extended to {}",
                          dir.string(), had, c.grains)};
    return {Reuse::resume, {}};
  }
  std::string list;
  for (const std::string& k : differ)
    list += (list.empty() ? "" : ", ") + k;
  return {Reuse::refused,
          dir.string() + " was written for another case (inputs that differ: " + list + ")"};
}

struct RunOutcome {
  bool finished = false;
  double seconds = 0.0;
  std::size_t worn_sites = 0;
};

// Temporary files of a writer that was killed (SIGKILL, power loss): nobody else writes here
// while we hold the output folder's lock, so any left are stale.
void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const fs::path& d : {dir, dir / "movie"})
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().filename().string().find(".tmp-") != std::string::npos)
        fs::remove(it->path(), ec);
}

// The movie's frame list, kept on disk beside the frames so a resumed run lists the frames
// written before the interrupt too (a frame rewritten after the resume replaces its entry).
class MovieIndex {
public:
  MovieIndex(const fs::path& dir, bool resume) : file_(dir / "movie" / "frames.txt") {
    if (!resume) {
      std::error_code ec;
      fs::remove_all(dir / "movie", ec); // an earlier run's frames must not mix with these
      return;
    }
    std::ifstream in(file_);
    double t = 0.0;
    for (std::string name; in >> t >> name;)
      frames_[name] = t;
  }
  void add(const std::string& name, double t) {
    frames_[name] = t;
    std::string text;
    for (const auto& [n, time] : frames_)
      text += fmt::format("{:.17g} {}\n", time, n);
    reports::write_text_atomically(file_, text);
  }
  std::vector<std::pair<double, std::string>> frames() const {
    std::vector<std::pair<double, std::string>> v;
    for (const auto& [n, t] : frames_)
      v.emplace_back(t, n);
    std::sort(v.begin(), v.end());
    return v;
  }

private:
  fs::path file_;
  std::map<std::string, double> frames_; // names sort by pass and step
};

// The one global calibration set (docs/g65.md), printed in every run and report.
CalibrationRecord calibration_of(const G65Case& c) {
  CalibrationRecord k;
  k.sand = c.sand;
  if (c.preset == Preset::thesis) {
    k.units = "normalized: l0 = t = 1, stresses / 100 GPa, site mass 0.07547 rho[g/cm3]";
    k.grain_load = "1.2 sqrt(L)/5 x sqrt(1 - X^2/a^2) x 4/9, a = round(29 sqrt(L))";
    k.speed_l0_per_time = c.speed_m_s;
    k.dt = c.dt_s;
    return k;
  }
  k.load_sharing = c.load_sharing;
  k.mass_scale = c.lattice.mass_scale;
  k.wheel_radius_m = c.wheel_radius_m;
  k.wheel_width_m = c.wheel_width_m;
  k.rubber_E_Pa = c.rubber_E_Pa;
  k.dt_safety = c.dt_safety;
  k.entry_ramp_spacings = c.entry_ramp_spacings;
  k.entry_spread_spacings = c.entry_spread_spacings;
  k.drive = c.drive;
  if (c.drive == GrainDrive::friction || c.drive == GrainDrive::friction_row)
    k.drag_friction = c.drag_friction;
  k.depth_limit = c.depth_limit;
  k.boundary = c.boundary;
  k.sides = c.sides;
  return k;
}

// The run's record once it has finished: inputs, totals, passes and the steady-state rate
// (msdm/include/msdm/wear_rate.hpp).
// seconds: this invocation's wall time, over passes_run passes (a resumed run's first pass may
// have been begun by the invocation before); earlier_s: the invocations' before it.
RunRecord g65_record(const SweepRun& run, const AbrasionSim& sim, double seconds, double earlier_s,
                     int passes_run) {
  const G65Case& c = run.c;
  const AbrasionTotals t = sim.totals();
  RunRecord r = record_of_case(run);
  r.calibration = calibration_of(c);
  r.lattice = {c.lattice.stencil, c.lattice.plane, c.lattice.surface,
               c.lattice.l0_m,    c.lattice.t_m,   c.lattice.mass_scale,
               {c.nx, c.ny},      c.grain_n,       c.grains};
  r.wheel = {c.load_N,
             c.relative_load,
             c.speed_m_s,
             sim.hertz().half_width_m,
             sim.hertz().p_max_Pa,
             sim.grain_load_N(0.0),
             c.depth_limit};
  r.time = {sim.dt_s(), sim.stable_step().dt_critical_s, c.dt_factor, sim.steps_per_pass_estimate(),
            t.steps};
  r.diagnostics = {t.ke_ie_ratio, sim.wave_speed_m_s(), c.speed_m_s / sim.wave_speed_m_s()};
  r.wear.count = c.wear_count == WearCount::clusters ? "clusters" : "isolated_sites";
  r.wear.worn_sites = t.worn_sites;
  r.wear.worn_isolated_sites = t.worn_isolated_sites;
  r.wear.above_surface_sites = t.above_surface_sites;
  r.wear.volume_loss_mm3 = t.volume_loss_mm3;
  r.wear.volume_unit = c.preset == Preset::thesis ? "sites (l0^2 t = 1)" : "mm^3";
  r.wear.mean_sand_damage_pct = t.mean_sand_damage_pct;
  r.wear.failed_matrix = t.failed_matrix_bonds;
  r.wear.failed_particle = t.failed_particle_bonds;
  r.wear.failed_interface = t.failed_interface_bonds;
  r.microstructure.reinforcement = c.reinforcement_fraction > 0.0 ? c.reinforcement.name : "";
  r.microstructure.fraction_asked = c.reinforcement_fraction;
  r.microstructure.fraction_achieved = sim.achieved_reinforcement_fraction();
  r.microstructure.particle_sites = c.reinforcement_sites;
  // JSON has no infinity: -1 stands for "no interface criterion".
  r.microstructure.interface_strength_Pa =
      c.lattice.interface_strength_Pa == kNever ? -1.0 : c.lattice.interface_strength_Pa;
  r.microstructure.seed = microstructure_seed(c);
  for (const PassResult& p : sim.passes())
    r.passes.push_back({p.steps, p.worn_sites, p.worn_isolated_sites, p.above_surface_sites,
                        p.sand_damage_pct, p.ke_ie_ratio(), p.broken_bonds,
                        p.sand_first_break_spacings, p.grain_max_lean_spacings,
                        p.grain_travel_spacings, p.unloaded_pct(), p.start_lift_spacings});
  r.seed = c.seed;

  // The steady-state rate, and the grains convergence check (issue 14): the rate a run of N
  // grains would give is the estimator on the first N passes (same seed, same passes), at N = 6,
  // 12, 18, 24, 36, 48, 60, 72, 96, 120, then every 48, and the whole run last.
  const PassSeries s = pass_series(r);
  RateRecord& w = r.wear_rate.emplace();
  w.rate = steady_wear_rate(s.loss, s.distance);
  w.unit = c.preset == Preset::thesis ? "sites per length unit" : "mm^3/m";
  w.method = std::string(kWearRateMethod);
  auto entry = [](const WearRate& x) {
    return RateRecord::AtPasses{x.passes, x.run_in_passes, x.rate_mm3_per_m, x.ci95_half_mm3_per_m,
                                x.stationary};
  };
  const std::size_t n_all = s.loss.size();
  for (std::size_t n = 6; n < n_all; n = n < 24    ? n + 6
                                         : n < 72  ? n + 12
                                         : n < 120 ? n + 24
                                                   : n + 48)
    w.by_passes.push_back(
        entry(steady_wear_rate({s.loss.begin(), s.loss.begin() + long(n)},
                               {s.distance.begin(), s.distance.begin() + long(n)})));
  w.by_passes.push_back(entry(w.rate));
  r.total_s = earlier_s + seconds;
  r.this_invocation_s = seconds;
  r.per_pass_s = seconds / double(std::max(1, passes_run));
  r.files = {"summary.json", "passes.csv", "final.vtu",      kCaseRecord, kHistoryFile,
             kWornSitesFile, kLogFile,     "checkpoint.bin", kWallRecord};
  if (c.movie_pass > 0) {
    r.files.push_back(fmt::format("pass{}.pvd", c.movie_pass));
    r.files.push_back("movie/");
  }
  return r;
}

// One run into 'dir'. Completion is marked by summary.json, written last.
RunOutcome run_one(const SweepRun& run, const fs::path& dir, bool resume, bool quiet,
                   bool show_progress) {
  fs::create_directories(dir);
  remove_stale_temporaries(dir);
  // A finished run asked for more grains: it is unfinished again until the last of them has
  // passed (an interrupt leaves a checkpoint, not the shorter run's summary).
  if (resume)
    fs::remove(dir / "summary.json");
  reports::write_text_atomically(dir / kCaseRecord, case_record(run.c));
  if (run.c.preset == Preset::thesis_code) { // seconds per run: no checkpoints, no progress bar
    const ReplicaRun r = run_thesis_code(run, dir);
    return {true, r.seconds, r.record.wear.worn_sites};
  }
  const auto t0 = Clock::now();
  AbrasionSim sim(run.c);
  const fs::path ckpt = dir / "checkpoint.bin";
  const fs::path wall = dir / kWallRecord;
  double earlier_s = 0.0;
  bool earlier_known = true;
  if (resume && fs::exists(ckpt)) {
    if (!fs::is_regular_file(ckpt)) // a FIFO would block the read forever
      throw InputError({ckpt.string(), 0}, "--resume", "\"" + ckpt.string() + "\"",
                       "a checkpoint must be a regular file (delete it to start the run afresh)");
    sim.restore_checkpoint(read_text(ckpt), ckpt.string());
    // Checkpoints written before the record existed have none (and a damaged one is no
    // better): the summary then counts this invocation alone, and the log says so.
    earlier_known = false;
    if (fs::is_regular_file(wall)) {
      const std::string text = read_text(wall);
      char* end = nullptr;
      earlier_s = std::strtod(text.c_str(), &end);
      earlier_known = end != text.c_str() && std::isfinite(earlier_s) && earlier_s >= 0.0;
      if (!earlier_known)
        earlier_s = 0.0;
    }
  } else {
    if (fs::exists(ckpt))
      fs::remove(ckpt); // a fresh run: an old checkpoint must not be picked up later
    fs::remove(wall);
  }
  auto write_checkpoint = [&](double total_s) {
    reports::write_text_atomically(ckpt, sim.checkpoint_bytes());
    reports::write_text_atomically(wall, fmt::format("{:.17g}\n", total_s));
  };

  const bool resumed = resume && fs::exists(ckpt);
  const int first_pass = sim.current_pass();
  TerminalProgress progress(quiet || !show_progress);
  MovieIndex movie(dir, resumed);
  StepRowsFile history(dir / kHistoryFile, reports::csv_header(history_columns()), 2, resumed,
                       sim.total_steps());
  StepRowsFile worn(dir / kWornSitesFile, reports::csv_header(worn_site_columns()), 1, resumed,
                    sim.total_steps());
  RunLog log(dir / kLogFile, run.c, run.name, resumed, sim.total_steps(), sim.passes().size());
  if (!resumed)
    log.line(fmt::format("threads: {}; dt {:.6g} s (stable limit {:.6g} s), about {} steps per "
                         "pass",
                         max_threads(), sim.dt_s(), sim.stable_step().dt_critical_s,
                         sim.steps_per_pass_estimate()));
  AbrasionCallbacks cb;
  cb.stop = &g_stop;
  cb.progress = [&](int pass, std::size_t step, std::size_t est) {
    progress.update(
        fmt::format("{}: pass {}/{}  step {:>8} of ~{}", run.name, pass, run.c.grains, step, est));
  };
  cb.history = [&](const HistoryRow& h) {
    history.add(reports::csv_line(history_columns(), h));
    if (log.passes_done(sim))
      log.write();
  };
  cb.worn = [&](const WornSite& w) { worn.add(reports::csv_line(worn_site_columns(), w)); };
  if (worn.starts_late())
    log.line(fmt::format("{} starts at step {}: the run's earlier steps were run by an msdm "
                         "that did not write it",
                         kWornSitesFile, sim.total_steps()));
  if (run.c.movie_pass > 0) {
    fs::create_directories(dir / "movie");
    cb.frame = [&](int pass, std::size_t step, double t) {
      const std::string name = fmt::format("movie/pass{}_{:08d}.vtu", pass, step);
      reports::write_frame_vtu(dir / name, sim.lattice());
      movie.add(name, t);
    };
  }
  if (resumed && !earlier_known)
    log.line(fmt::format("no readable {} beside the checkpoint: timings_s.total counts this "
                         "invocation only",
                         kWallRecord));
  auto save = [&] {
    write_checkpoint(earlier_s + seconds_since(t0));
    history.write();
    worn.write();
    log.passes_done(sim);
    log.write();
  };
  cb.checkpoint = save;
  const bool done = sim.run(cb);
  progress.done();
  RunOutcome out;
  out.seconds = seconds_since(t0);
  if (!done) {
    log.line(fmt::format("interrupted at pass {}, step {}; checkpoint written; continue with "
                         "--resume",
                         sim.current_pass() + 1, sim.total_steps()));
    save();
    return out;
  }

  const AbrasionTotals t = sim.totals();
  const Lattice& lat = sim.lattice();
  if (const auto frames = movie.frames(); !frames.empty())
    reports::write_pvd(dir / fmt::format("pass{}.pvd", run.c.movie_pass), frames);
  // The strains of the final state; NaN where the bonds left cannot carry one (worn away,
  // failed around a site, or a square with a broken edge).
  reports::write_lattice_vtu(dir / "final.vtu", lat, site_volumetric_strain(lat),
                             cell_volumetric_strain(lat));
  reports::write_text_atomically(dir / "passes.csv", passes_csv(sim.passes()));
  log.passes_done(sim);
  history.write();
  worn.write();

  const int passes_run = sim.current_pass() - first_pass;
  const RunRecord rec = g65_record(run, sim, out.seconds, earlier_s, passes_run);
  const G65Case& c = run.c;
  const WearRate& rate = rec.wear_rate->rate;
  const bool thesis_units = c.preset == Preset::thesis;
  log.line(fmt::format("done: worn {} sites ({:.6g} {}), wear rate {:.6g} {}{}, sand damage "
                       "{:.1f} %, KE/IE {:.3g}, {} steps",
                       t.worn_sites, thesis_units ? double(t.worn_sites) : t.volume_loss_mm3,
                       thesis_units ? "sites" : "mm^3", rate.rate_mm3_per_m,
                       thesis_units ? "sites per length unit" : "mm^3/m",
                       !rate.run_in_settled
                           ? fmt::format(" (run-in not settled: MSER cuts {} of {} "
                                         "passes; run longer)",
                                         rate.late_run_in_passes, rate.passes)
                       : rate.stationary ? std::string()
                                         : std::string(" (not stationary)"),
                       t.mean_sand_damage_pct, t.ke_ie_ratio, t.steps));
  log.line(fmt::format("seconds: {:.2f} this invocation, {:.2f} per pass, {:.2f} the whole run",
                       out.seconds, out.seconds / double(std::max(1, passes_run)), rec.total_s));
  const ForceField::ContactCounts cc = sim.contact_counts();
  log.line(fmt::format("contact list this invocation: {} builds and {} staleness scans over a "
                       "region of {:.0f} of the {} contact sites on average, {} builds of the "
                       "region",
                       cc.list_builds, cc.scans, cc.mean_region_sites, cc.contact_sites,
                       cc.region_builds));
  log.write(); // before summary.json, which marks the run complete
  // The final state stays: `--resume` with more grains continues the run from it, and the
  // extension's total starts from this summary's.
  write_checkpoint(rec.total_s);
  write_run_record(dir, rec);
  out.finished = true;
  out.worn_sites = t.worn_sites;
  return out;
}

} // namespace

int run_g65(const G65File& f, const G65RunOptions& opt) {
  // Everything that can reject the input happens before any folder is touched.
  for (const SweepRun& r : f.runs)
    if (r.c.preset != Preset::thesis_code) // the replica's inputs are checked when the case is read
      AbrasionSim probe(r.c);
  // Then the output folder: refused before any run if it cannot be one, locked while we write
  // (MPI: rank 0 holds the lock for all ranks).
  const reports::OutputFolder claim(opt.out, opt.rank == 0);
  if (opt.overwrite && opt.rank == 0)
    claim.clear_contents();
  if (opt.ranks > 1)
    MPI_Barrier(MPI_COMM_WORLD); // no rank writes before the folder is cleared
  if (opt.resume) {              // every reused result checked before any run starts
    std::string why;
    std::size_t bad = 0;
    for (const SweepRun& r : f.runs) {
      const Reuse u = check_reuse(f.has_sweep ? opt.out / "runs" / r.name : opt.out, r.c);
      if (u.kind == Reuse::refused && ++bad <= 3) // the first few say enough
        why += (why.empty() ? "" : "; ") + u.why;
    }
    if (bad > 3)
      why += fmt::format("; and {} more run folders", bad - 3);
    if (bad > 0)
      throw InputError({f.base.file, 0}, "--resume", "\"" + opt.out.string() + "\"",
                       why + "; resume with the case that wrote it, or run without --resume to "
                             "start afresh");
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  if (!f.has_sweep) {
    const SweepRun& r = f.runs.front();
    if (opt.resume && check_reuse(opt.out, r.c).kind == Reuse::finished) {
      fmt::print("{}: already complete (summary.json present); nothing to resume\n",
                 opt.out.string());
      return 0;
    }
    const RunOutcome o = run_one(r, opt.out, opt.resume, opt.quiet, true);
    if (!o.finished) {
      fmt::print(stderr, "msdm: interrupted; checkpoint written to {}; continue with --resume\n",
                 (opt.out / "checkpoint.bin").string());
      return 130;
    }
    const RunRecord s = *read_run_record(opt.out);
    if (r.c.preset == Preset::thesis_code) {
      const json& tc = s.thesis_code;
      fmt::print("thesis-code replica on {} at relative load {:g} (switches {}): ed {}, kk {}, "
                 "{} sand steps, {} metal sub-steps, {} particles, ended by {}; isolated sites "
                 "anywhere {}, cut-off sites {}; {:.1f} s\n",
                 r.c.specimen.name, r.c.relative_load,
                 tc["switches"]["all_literal"].get<bool>() ? "all literal" : "some changed",
                 tc["ed"].get<long>(), tc["kk"].get<long>(), tc["sand_steps"].get<long>(),
                 tc["metal_substeps"].get<long>(), tc["particles_released"].get<int>(),
                 tc["end"].get<std::string>(), tc["isolated_sites_whole_specimen"].get<long>(),
                 tc["cluster_sites"].get<long>(), o.seconds);
      fmt::print("  wrote {}/{{summary.json, final.vtu{}}}\n", opt.out.string(),
                 r.c.movie_pass > 0 ? ", run.pvd" : "");
      return 0;
    }
    fmt::print("g65 ({} preset): {} on {}, {} grains: worn {} sites ({:.6g} {}), thesis count {}, "
               "sand damage {:.1f} %\n",
               to_string(r.c.preset), r.c.sand.name, r.c.specimen.name, r.c.grains, o.worn_sites,
               s.wear.volume_loss_mm3, s.wear.volume_unit, s.wear.worn_isolated_sites,
               s.wear.mean_sand_damage_pct);
    fmt::print("  dt {:.4g} (limit {:.4g}), {} steps, KE/IE {:.3g}, v/c {:.3g}, {:.1f} s\n",
               s.time.dt_s, s.time.dt_critical_s, s.time.steps, s.diagnostics.ke_ie_ratio,
               s.diagnostics.speed_over_wave_speed, o.seconds);
    fmt::print("  wrote {}/{{summary.json, passes.csv, final.vtu, history.csv, worn_sites.csv, "
               "log.txt{}}}\n",
               opt.out.string(),
               r.c.movie_pass > 0 ? fmt::format(", pass{}.pvd", r.c.movie_pass) : "");
    return 0;
  }

  // A sweep: runs split over MPI ranks (index modulo size), then over worker threads, each
  // run on one thread (results do not depend on the split).
  std::vector<std::size_t> mine;
  std::size_t skipped = 0; // this rank's runs already finished (--resume)
  for (std::size_t i = 0; i < f.runs.size(); ++i)
    if (int(i % std::size_t(opt.ranks)) == opt.rank) {
      if (opt.resume &&
          check_reuse(opt.out / "runs" / f.runs[i].name, f.runs[i].c).kind == Reuse::finished)
        ++skipped;
      else
        mine.push_back(i);
    }
  fs::create_directories(opt.out / "runs");
  const int jobs = std::max(1, std::min<int>(opt.jobs, int(mine.size())));
  if (opt.rank == 0)
    fmt::print("sweep {}: {} runs ({} on this rank of {}, {} already done), {} worker(s); "
               "each run's progress: {}/runs/<run>/log.txt\n",
               f.base.file, f.runs.size(), mine.size() + skipped, opt.ranks, skipped, jobs,
               opt.out.string());
  std::fflush(stdout);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::mutex print_mutex;
  std::exception_ptr error;
  // OpenMP's thread count is per thread: a std::thread starts with the default, not the one
  // --threads set on this thread, so a single worker is handed it explicitly.
  const int threads_per_run = jobs > 1 ? 1 : max_threads();
  auto worker = [&] {
    omp_set_num_threads(threads_per_run);
    while (!g_stop.load()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= mine.size())
        break;
      const SweepRun& r = f.runs[mine[k]];
      try {
        const RunOutcome o =
            run_one(r, opt.out / "runs" / r.name, opt.resume, opt.quiet, jobs == 1);
        std::lock_guard<std::mutex> lock(print_mutex);
        if (o.finished) {
          fmt::print("  [{}/{}] {}: worn {} sites, {:.1f} s\n", ++finished, mine.size(), r.name,
                     o.worn_sites, o.seconds);
          // Rewritten as each run finishes, so a sweep killed outright (no SIGINT, no end)
          // still leaves a table of what finished; the last write, below, is the whole sweep's.
          if (opt.rank == 0)
            write_sweep_table(f, opt.out);
        }
        std::fflush(stdout);
      } catch (...) {
        std::lock_guard<std::mutex> lock(print_mutex);
        if (!error)
          error = std::current_exception();
        g_stop.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back(worker);
  for (std::thread& t : pool)
    t.join();
  if (error)
    std::rethrow_exception(error);
  int interrupted = g_stop.load() ? 1 : 0;
  if (opt.ranks > 1) {
    int any = 0;
    MPI_Allreduce(&interrupted, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    interrupted = any;
  }
  if (opt.rank == 0) {
    write_sweep_table(f, opt.out);
    fmt::print("  wrote {}/sweep.csv and runs/<name>/\n", opt.out.string());
  }
  if (interrupted) {
    if (opt.rank == 0)
      fmt::print(stderr, "msdm: interrupted; finished runs are kept, unfinished ones have a "
                         "checkpoint; continue with --resume\n");
    return 130;
  }
  return 0;
}

} // namespace msdm::runner
