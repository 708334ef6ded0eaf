#pragma once
// sites.csv of a pressed-sand run (one row per site, for spreadsheets), declared once
// (csv_table.hpp): the writer makes the header and the lines from the list, `msdm schema
// sites.csv` prints it for docs/outputs.md.

#include "msdm/lattice.hpp"
#include "msdm/strain.hpp"
#include "msdm_reports/csv_table.hpp"

#include <filesystem>
#include <vector>

namespace msdm::runner {

struct SiteRow {
  const Lattice& lat;
  const SiteStrain& strain;
  std::size_t site = 0;
};

const std::vector<reports::CsvColumn<SiteRow>>& sites_columns();

void write_sites_csv(const std::filesystem::path& path, const Lattice& lat,
                     const SiteStrain& strain);

} // namespace msdm::runner
