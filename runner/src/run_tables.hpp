#pragma once
// The per-run CSV files of a rubber-wheel run, declared once (csv_table.hpp):
// passes.csv (one row per grain pass), history.csv (one row per wear check) and worn_sites.csv
// (one row per specimen site worn).

#include "msdm/abrasion.hpp"
#include "msdm_reports/csv_table.hpp"

#include <vector>

namespace msdm::runner {

struct PassRow {
  int pass = 0; // 1-based
  const PassResult* p = nullptr;
};

const std::vector<reports::CsvColumn<PassRow>>& passes_columns();
const std::vector<reports::CsvColumn<HistoryRow>>& history_columns();
const std::vector<reports::CsvColumn<WornSite>>& worn_site_columns();

std::string passes_csv(const std::vector<PassResult>& passes);

} // namespace msdm::runner
