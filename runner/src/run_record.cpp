#include "msdm_runner/run_record.hpp"

#include "msdm/parallel.hpp"
#include "msdm_reports/atomic_file.hpp"
#include "msdm_reports/summary_header.hpp"
#include "read_text.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <type_traits>

namespace msdm::runner {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each choice's values, to read a name back into its enum (to_string gives the name).
constexpr std::array kPresets = {Preset::physical, Preset::thesis, Preset::thesis_code};
constexpr std::array kDepthLimits = {DepthLimit::surface, DepthLimit::none, DepthLimit::bands,
                                     DepthLimit::worn_surface};
constexpr std::array kBoundaries = {SpecimenBoundary::fixed, SpecimenBoundary::absorbing};
constexpr std::array kSides = {SpecimenSides::fixed, SpecimenSides::periodic};
constexpr std::array kStencils = {Stencil::von_neumann, Stencil::moore};
constexpr std::array kPlanes = {PlaneMode::stress, PlaneMode::strain};
constexpr std::array kSurfaces = {SurfaceRule::uniform, SurfaceRule::node_based};
constexpr auto kDrives = kGrainDrives;

template <class E> const auto& values_of() {
  if constexpr (std::is_same_v<E, Preset>)
    return kPresets;
  else if constexpr (std::is_same_v<E, DepthLimit>)
    return kDepthLimits;
  else if constexpr (std::is_same_v<E, SpecimenBoundary>)
    return kBoundaries;
  else if constexpr (std::is_same_v<E, SpecimenSides>)
    return kSides;
  else if constexpr (std::is_same_v<E, Stencil>)
    return kStencils;
  else if constexpr (std::is_same_v<E, PlaneMode>)
    return kPlanes;
  else if constexpr (std::is_same_v<E, GrainDrive>)
    return kDrives;
  else
    return kSurfaces;
}

// The field list walks a record with one of these two: the writer fills a JSON object from
// the record, the reader fills the record from one. 'number_or_null' is a number JSON cannot
// hold (an infinite interval, a diagnostic not computed): null, read back as 'null_means'.
class Writer {
public:
  explicit Writer(json& j) : j_(j) { j_ = json::object(); }
  static constexpr bool reading = false;

  template <class T> void value(const char* key, const T& v) { j_[key] = v; }
  template <class T> void later(const char* key, const T& v) { value(key, v); }
  template <class T> void later_or(const char* key, const T& v, const T& /*absent_means*/) {
    value(key, v);
  }
  void number_or_null(const char* key, const double& v, double /*null_means*/) {
    j_[key] = std::isfinite(v) ? json(v) : json();
  }
  void later_number_or_null(const char* key, const double& v, double null_means) {
    number_or_null(key, v, null_means);
  }
  template <class E> void choice(const char* key, const E& e) {
    j_[key] = std::string(to_string(e));
  }
  template <class E> void later_choice(const char* key, const E& e) { choice(key, e); }
  // Written for the reader's sake (eps_y from sigma_y and E), not read back.
  void derived(const char* key, double v) { j_[key] = v; }
  template <class F> void object(const char* key, F&& fields) {
    Writer sub(j_[key]);
    fields(sub);
  }
  template <class T, class F> void rows(const char* key, const std::vector<T>& v, F&& fields) {
    json a = json::array();
    for (const T& row : v) {
      json o;
      Writer w(o);
      fields(w, row);
      a.push_back(std::move(o));
    }
    j_[key] = std::move(a);
  }
  template <class T, class F>
  void later_rows(const char* key, const std::vector<T>& v, F&& fields) {
    rows(key, v, fields);
  }
  template <class T, class F>
  void optional_object(const char* key, const std::optional<T>& v, F&& fields) {
    if (v)
      object(key, [&](Writer& w) { fields(w, *v); });
  }
  void document(const char* key, const json& v) { j_[key] = v; }
  void optional_document(const char* key, const json& v) {
    if (!v.is_null())
      j_[key] = v;
  }

private:
  json& j_;
};

class Reader {
public:
  Reader(const json& j, std::string file, std::string path)
      : j_(j), file_(std::move(file)), path_(std::move(path)) {
    if (!j_.is_object())
      fail("", "is not an object");
  }
  static constexpr bool reading = true;

  template <class T> void value(const char* key, T& v) { read(key, at(key), v); }
  // A key earlier versions did not write: absent keeps the default.
  template <class T> void later(const char* key, T& v) {
    if (j_.contains(key))
      value(key, v);
  }
  // A key earlier versions did not write, whose absence means 'absent_means'.
  template <class T> void later_or(const char* key, T& v, const T& absent_means) {
    if (j_.contains(key))
      value(key, v);
    else
      v = absent_means;
  }
  void number_or_null(const char* key, double& v, double null_means) {
    const json& x = at(key);
    if (x.is_null())
      v = null_means;
    else
      read(key, x, v);
  }
  void later_number_or_null(const char* key, double& v, double null_means) {
    if (j_.contains(key))
      number_or_null(key, v, null_means);
  }
  template <class E> void choice(const char* key, E& e) {
    std::string name;
    value(key, name);
    for (E candidate : values_of<E>())
      if (name == to_string(candidate)) {
        e = candidate;
        return;
      }
    fail(key, fmt::format("holds '{}', which this version does not know", name));
  }
  // A choice earlier versions did not write: absent keeps the default.
  template <class E> void later_choice(const char* key, E& e) {
    if (j_.contains(key))
      choice(key, e);
  }
  void derived(const char*, double) {}
  template <class F> void object(const char* key, F&& fields) {
    Reader sub(at(key), file_, where(key));
    fields(sub);
  }
  template <class T, class F> void rows(const char* key, std::vector<T>& v, F&& fields) {
    const json& a = at(key);
    if (!a.is_array())
      fail(key, "is not an array");
    v.clear();
    for (std::size_t k = 0; k < a.size(); ++k) {
      Reader r(a[k], file_, fmt::format("{}[{}]", where(key), k));
      fields(r, v.emplace_back());
    }
  }
  template <class T, class F> void later_rows(const char* key, std::vector<T>& v, F&& fields) {
    if (j_.contains(key))
      rows(key, v, fields);
  }
  template <class T, class F>
  void optional_object(const char* key, std::optional<T>& v, F&& fields) {
    v.reset();
    if (!j_.contains(key) || j_[key].is_null())
      return;
    object(key, [&](Reader& r) { fields(r, v.emplace()); });
  }
  void document(const char* key, json& v) { v = at(key); }
  void optional_document(const char* key, json& v) { v = j_.contains(key) ? j_[key] : json(); }

private:
  std::string where(const char* key) const {
    return path_.empty() ? std::string(key) : path_ + "." + key;
  }
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    const std::string k = *key ? where(key) : (path_.empty() ? std::string("(top)") : path_);
    throw std::runtime_error(fmt::format("{}: key {} {}", file_, k, what));
  }
  const json& at(const char* key) const {
    if (!j_.contains(key))
      fail(key, "is missing (a summary.json of another version of msdm: rerun the run)");
    return j_[key];
  }
  template <class T> void read(const char* key, const json& x, T& v) const {
    try {
      if constexpr (std::is_same_v<T, double>) {
        if (!x.is_number())
          throw std::invalid_argument("not a number");
      }
      v = x.get<T>();
    } catch (const std::exception&) {
      fail(key, fmt::format("holds {}, not the type this version writes", x.dump()));
    }
  }

  const json& j_;
  std::string file_, path_;
};

// The field list: every key of a rubber-wheel summary.json, once. Which keys a run writes
// depends on its preset (the replica computes no energies and no rate), as docs/outputs.md
// declares them (runner/src/summary_schema.cpp; a test checks a written summary against it).
template <class Io, class M> void material_fields(Io& io, M& m) {
  io.value("name", m.name);
  io.value("E_Pa", m.E_Pa);
  io.value("sigma_y_Pa", m.sigma_y_Pa);
  io.value("sigma_T_Pa", m.sigma_T_Pa);
  io.derived("eps_y", m.eps_y());
  io.value("eps_T", m.eps_T);
  io.value("eps_f", m.eps_f);
  io.derived("Ep_Pa", m.Ep_Pa());
  io.value("rho_kg_m3", m.rho_kg_m3);
  io.value("poisson", m.poisson);
  io.value("brittle", m.brittle);
  io.later("hardness_HRC", m.hardness_HRC);
  io.value("source", m.source);
}

template <class Io, class R> void calibration_fields(Io& io, R& r) {
  auto& c = r.calibration;
  io.object("calibration", [&](Io& o) {
    Preset p = r.preset;
    o.choice("preset", p); // the same as the record's (read first)
    if (p == Preset::physical) {
      o.value("load_sharing", c.load_sharing);
      o.value("mass_scale", c.mass_scale);
      o.value("wheel_radius_m", c.wheel_radius_m);
      o.value("wheel_width_m", c.wheel_width_m);
      o.value("rubber_E_Pa", c.rubber_E_Pa);
      o.value("dt_safety", c.dt_safety);
      // Added 2026-12-22: a summary written before has no ramp (0).
      o.later_number_or_null("entry_ramp_spacings", c.entry_ramp_spacings, 0.0);
      // Added 2026-12-24: a summary written before started every grain at the same place (0).
      o.later_number_or_null("entry_spread_spacings", c.entry_spread_spacings, 0.0);
      // Added 2026-12-22: a summary written before used the velocity reset.
      o.later_choice("drive", c.drive);
      // The friction drag's coefficient; null (read back as 0) for the other drags.
      double mu = (c.drive == GrainDrive::friction || c.drive == GrainDrive::friction_row)
                      ? c.drag_friction
                      : kNaN;
      o.later_number_or_null("drag_friction", mu, kNaN);
      if constexpr (Io::reading)
        c.drag_friction = std::isfinite(mu) ? mu : 0.0;
      o.choice("depth_limit", c.depth_limit);
      o.choice("boundary", c.boundary);
      // Added 2026-12-25: a summary written before had fixed sides.
      o.later_choice("sides", c.sides);
    } else if (p == Preset::thesis) {
      o.value("units", c.units);
      o.value("grain_load", c.grain_load);
      o.value("speed_l0_per_time", c.speed_l0_per_time);
      o.value("dt", c.dt);
    } else {
      o.value("units", c.units);
      o.value("input_line", c.input_line);
      o.value("note", c.note);
    }
    if (p != Preset::thesis_code)
      o.object("sand", [&](Io& s) { material_fields(s, c.sand); });
  });
}

template <class Io, class R> void rate_fields(Io& io, R& r) {
  io.optional_object("wear_rate", r.wear_rate, [](Io& o, auto& w) {
    auto& x = w.rate;
    o.value("rate", x.rate_mm3_per_m);
    o.number_or_null("ci95_half", x.ci95_half_mm3_per_m, kInf);
    o.later_number_or_null("u_stat", x.u_stat_mm3_per_m, kInf);
    o.value("unit", w.unit);
    o.value("passes", x.passes);
    o.value("run_in_passes", x.run_in_passes);
    o.value("batches", x.batches);
    o.value("stationary", x.stationary);
    o.later_number_or_null("drift_per_batch", x.drift_per_batch_mm3_per_m, kNaN);
    o.later_number_or_null("drift_ci95_half", x.drift_ci95_half, kInf);
    o.later("run_in_settled", x.run_in_settled);
    o.later("late_run_in_passes", x.late_run_in_passes);
    o.later_number_or_null("u_run_in", x.u_run_in_mm3_per_m, kNaN);
    o.later("method", w.method);
    o.later_rows("by_passes", w.by_passes, [](Io& b, auto& a) {
      b.value("passes", a.passes);
      b.value("rate", a.rate);
      b.number_or_null("ci95_half", a.ci95_half, kInf);
      b.value("run_in_passes", a.run_in_passes);
      b.value("stationary", a.stationary);
    });
  });
}

template <class Io, class R> void record_fields(Io& io, R& r) {
  const bool replica = r.preset == Preset::thesis_code; // the preset is read first
  std::string problem = "g65";
  io.value("tool", r.tool);
  io.value("version", r.version);
  io.value("problem", problem);
  io.choice("preset", r.preset);
  io.value("case_file", r.case_file);
  io.value("materials_file", r.materials_file);
  io.value("run", r.run);
  io.value("swept", r.swept);
  io.document("inputs", r.inputs);
  calibration_fields(io, r);
  io.value("threads", r.threads);
  io.object("specimen", [&](Io& o) { material_fields(o, r.specimen); });
  io.object("lattice", [&](Io& o) {
    auto& l = r.lattice;
    o.choice("stencil", l.stencil);
    if (!replica) {
      o.choice("plane", l.plane);
      o.choice("surface", l.surface);
      o.value("thickness_m", l.thickness_m);
      o.value("mass_scale", l.mass_scale);
    }
    o.value("spacing_m", l.spacing_m);
    o.value("specimen_sites", l.specimen_sites);
    o.value("grain_sites", l.grain_sites);
    o.value("grains", l.grains);
  });
  io.object("wheel", [&](Io& o) {
    auto& w = r.wheel;
    o.value("relative_load", w.relative_load);
    o.value("speed_m_s", w.speed_m_s);
    if (!replica) {
      o.value("load_N", w.load_N);
      o.value("hertz_half_width_m", w.hertz_half_width_m);
      o.value("hertz_p_max_Pa", w.hertz_p_max_Pa);
      o.value("peak_grain_load_N", w.peak_grain_load_N);
      o.choice("depth_limit", w.depth_limit);
    }
  });
  io.object("time", [&](Io& o) {
    auto& t = r.time;
    o.value("dt_s", t.dt_s);
    o.value("steps", t.steps);
    if (!replica) {
      o.value("dt_critical_s", t.dt_critical_s);
      o.value("dt_factor", t.dt_factor);
      o.value("steps_per_pass_estimate", t.steps_per_pass_estimate);
    }
  });
  io.object("diagnostics", [&](Io& o) {
    auto& d = r.diagnostics;
    o.number_or_null("ke_ie_ratio", d.ke_ie_ratio, kNaN);
    o.number_or_null("speed_over_wave_speed", d.speed_over_wave_speed, kNaN);
    if (!replica)
      o.value("wave_speed_m_s", d.wave_speed_m_s);
  });
  io.object("wear", [&](Io& o) {
    auto& w = r.wear;
    o.value("count", w.count);
    o.value("worn_sites", w.worn_sites);
    o.value("worn_isolated_sites", w.worn_isolated_sites);
    o.value("above_surface_sites", w.above_surface_sites);
    if (replica)
      o.value("cluster_sites", w.cluster_sites);
    o.value("volume_loss_mm3", w.volume_loss_mm3);
    o.value("volume_unit", w.volume_unit);
    o.value("mean_sand_damage_pct", w.mean_sand_damage_pct);
    o.object("failed_bonds", [&](Io& f) {
      f.value("matrix", w.failed_matrix);
      f.value("particle", w.failed_particle);
      f.value("interface", w.failed_interface);
    });
  });
  io.object("microstructure", [&](Io& o) {
    auto& m = r.microstructure;
    o.value("reinforcement", m.reinforcement);
    o.value("fraction_asked", m.fraction_asked);
    o.value("fraction_achieved", m.fraction_achieved);
    o.value("particle_sites", m.particle_sites);
    o.value("interface_strength_Pa", m.interface_strength_Pa);
    o.value("seed", m.seed);
  });
  if (!replica) {
    io.rows("passes", r.passes, [](Io& o, auto& p) {
      o.value("steps", p.steps);
      o.value("worn_sites", p.worn_sites);
      o.value("worn_isolated_sites", p.worn_isolated_sites);
      o.value("above_surface_sites", p.above_surface_sites);
      o.value("sand_damage_pct", p.sand_damage_pct);
      o.value("ke_ie_ratio", p.ke_ie_ratio);
      o.value("broken_bonds", p.broken_bonds);
      o.later_number_or_null("sand_first_break_spacings", p.sand_first_break_spacings, kNaN);
      o.later_number_or_null("grain_max_lean_spacings", p.grain_max_lean_spacings, 0.0);
      // Added 2026-12-25: null in a summary written before, and where nothing of the grain
      // was left at the pass's end.
      o.later_number_or_null("grain_travel_spacings", p.grain_travel_spacings, kNaN);
      o.later_number_or_null("unloaded_pct", p.unloaded_pct, kNaN);
      // Added 2026-12-25 (evening): null in a summary written before.
      o.later_number_or_null("start_lift_spacings", p.start_lift_spacings, kNaN);
    });
    rate_fields(io, r);
  }
  io.value("seed", r.seed);
  io.object("timings_s", [&](Io& o) {
    o.value("total", r.total_s);
    // Summaries before this_invocation counted the last invocation alone as the total.
    if (!replica) {
      o.later_or("this_invocation", r.this_invocation_s, r.total_s);
      o.value("per_pass", r.per_pass_s);
    }
  });
  io.optional_document("thesis_code", r.thesis_code);
  io.value("files", r.files);
  if (Io::reading && problem != "g65")
    throw std::runtime_error("summary.json of problem '" + problem + "', not a rubber-wheel run");
}

} // namespace

json material_summary_json(const Material& m) {
  json j;
  Writer w(j);
  material_fields(w, m);
  return j;
}

json to_summary_json(const RunRecord& r) {
  json j;
  Writer w(j);
  record_fields(w, r);
  return j;
}

RunRecord from_summary_json(const json& j, const std::string& file) {
  RunRecord r;
  Reader top(j, file, "");
  // The preset decides which keys follow, so it is read before the walk.
  top.choice("preset", r.preset);
  record_fields(top, r);
  if (r.wear_rate) {
    // A summary written before u_stat was stored: the standard error from its half-width.
    WearRate& w = r.wear_rate->rate;
    const bool has_u_stat = j.at("wear_rate").contains("u_stat");
    if (!has_u_stat)
      w.u_stat_mm3_per_m = std::isfinite(w.ci95_half_mm3_per_m) && w.batches >= 2
                               ? w.ci95_half_mm3_per_m / t_quantile_975(double(w.batches - 1))
                               : kInf;
    if (!j.at("wear_rate").contains("u_run_in"))
      w.u_run_in_mm3_per_m = kNaN; // unknown: an empty cell
  }
  return r;
}

RunRecord record_of_case(const SweepRun& run) {
  const G65Case& c = run.c;
  RunRecord r;
  const json header = reports::summary_header("msdm run");
  r.tool = header["tool"].get<std::string>();
  r.version = header["version"].get<std::string>();
  r.preset = c.preset;
  r.case_file = c.file;
  r.materials_file = c.materials_file;
  r.run = run.name;
  for (const auto& [k, v] : run.values)
    r.swept[k] = v;
  r.inputs = json::parse(*c.toml_json);
  r.threads = max_threads();
  r.specimen = c.specimen;
  return r;
}

void write_run_record(const fs::path& run_folder, const RunRecord& r) {
  reports::write_text_atomically(run_folder / "summary.json", to_summary_json(r).dump(2) + "\n");
}

std::optional<RunRecord> read_run_record(const fs::path& run_folder) {
  const fs::path p = run_folder / "summary.json";
  if (!fs::exists(p))
    return std::nullopt;
  json j;
  try {
    j = json::parse(read_text(p));
  } catch (const json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: not JSON ({})", p.string(), e.what()));
  }
  return from_summary_json(j, p.string());
}

PassSeries pass_series(const RunRecord& r) {
  // A pass slides the distance the wheel carried its grain; the thesis preset counts sites.
  const double site_volume_mm3 =
      r.preset == Preset::thesis
          ? 1.0
          : r.lattice.spacing_m * r.lattice.spacing_m * r.lattice.thickness_m * 1e9;
  PassSeries s;
  for (const PassRecord& p : r.passes) {
    s.loss.push_back(double(p.worn_sites) * site_volume_mm3);
    s.distance.push_back(double(p.steps) * r.time.dt_s * r.wheel.speed_m_s);
  }
  return s;
}

} // namespace msdm::runner
