#include "msdm_reports/site_csv.hpp"

#include "msdm_reports/atomic_file.hpp"

#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace msdm::reports {

void write_site_csv(const std::filesystem::path& path, const Lattice& lat, const SiteStrain& site) {
  write_stream_atomically(path, [&](std::ostream& out) {
    out << "site,body,i,j,phase,fixed,X_m,Y_m,ux_m,uy_m,tr_eps,det_F_minus_1\n";
    for (std::size_t s = 0; s < lat.size(); ++s) {
      const Body& b = lat.bodies[lat.body[s]];
      const std::size_t local = s - b.first_site;
      out << fmt::format("{},{},{},{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", s,
                         b.name, local % b.nx, local / b.nx, lat.phases[lat.phase[s]].name,
                         int(lat.fix[s]), lat.X[s], lat.Y[s], lat.x[s] - lat.X[s],
                         lat.y[s] - lat.Y[s], site.tr_eps[s], site.det_F_minus_1[s]);
    }
  });
}

} // namespace msdm::reports
