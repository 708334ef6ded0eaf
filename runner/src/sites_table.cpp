#include "sites_table.hpp"

#include "msdm_reports/atomic_file.hpp"

namespace msdm::runner {

namespace {
// Round-trip precision: a spreadsheet or a script reads back the double the run computed.
std::string g17(double v) {
  return fmt::format("{:.17g}", v);
}
const Body& body_of(const SiteRow& r) {
  return r.lat.bodies[r.lat.body[r.site]];
}
std::size_t local(const SiteRow& r) {
  return r.site - body_of(r).first_site;
}
} // namespace

const std::vector<reports::CsvColumn<SiteRow>>& sites_columns() {
  static const std::vector<reports::CsvColumn<SiteRow>> cols = {
      {"site", "", "site index, 0-based, as in lattice.vtu's site_id",
       [](const SiteRow& r) { return fmt::format("{}", r.site); }},
      {"body", "", "the body the site belongs to, by name (block, grain)",
       [](const SiteRow& r) { return body_of(r).name; }},
      {"i", "", "column in its body, 0 at the left",
       [](const SiteRow& r) { return fmt::format("{}", local(r) % body_of(r).nx); }},
      {"j", "", "row in its body, 0 the lowest",
       [](const SiteRow& r) { return fmt::format("{}", local(r) / body_of(r).nx); }},
      {"phase", "", "the site's material phase",
       [](const SiteRow& r) { return r.lat.phases[r.lat.phase[r.site]].name; }},
      {"fixed", "", "bit 1: x fixed, bit 2: y fixed (as lattice.vtu)",
       [](const SiteRow& r) { return fmt::format("{}", int(r.lat.fix[r.site])); }},
      {"X_m", "m", "reference position, x", [](const SiteRow& r) { return g17(r.lat.X[r.site]); }},
      {"Y_m", "m", "reference position, y", [](const SiteRow& r) { return g17(r.lat.Y[r.site]); }},
      {"ux_m", "m", "displacement, x",
       [](const SiteRow& r) { return g17(r.lat.x[r.site] - r.lat.X[r.site]); }},
      {"uy_m", "m", "displacement, y",
       [](const SiteRow& r) { return g17(r.lat.y[r.site] - r.lat.Y[r.site]); }},
      {"tr_eps", "",
       "volumetric strain at the site (nan where its intact bonds do not span the plane)",
       [](const SiteRow& r) { return g17(r.strain.tr_eps[r.site]); }},
      {"det_F_minus_1", "", "det F - 1 at the site (nan as tr_eps)",
       [](const SiteRow& r) { return g17(r.strain.det_F_minus_1[r.site]); }},
  };
  return cols;
}

void write_sites_csv(const std::filesystem::path& path, const Lattice& lat,
                     const SiteStrain& strain) {
  const auto& cols = sites_columns();
  reports::write_stream_atomically(path, [&](std::ostream& out) {
    out << reports::csv_header(cols);
    for (std::size_t s = 0; s < lat.size(); ++s)
      out << reports::csv_line(cols, SiteRow{lat, strain, s});
  });
}

} // namespace msdm::runner
