#pragma once
// Site fields as CSV (one row per site, SI units in the column names) for spreadsheets.

#include "msdm/lattice.hpp"
#include "msdm/strain.hpp"

#include <filesystem>

namespace msdm::reports {

void write_site_csv(const std::filesystem::path& path, const Lattice& lat, const SiteStrain& site);

} // namespace msdm::reports
