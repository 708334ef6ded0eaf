#pragma once
// msdm-validate's `schema FILE [--check WRITTEN]`: every report file it declares (the wear
// report's claims.csv and summary.json, the ladder's, the strain report's summary.json and
// report.vtm, the figures' CSVs and figures.json), printed as docs/outputs.md's tables or
// held against a written file.

#include <filesystem>
#include <string>
#include <vector>

namespace msdm::validation {

const std::vector<std::string>& report_schema_files();

// Prints the declaration of 'file' (check empty), or checks the written file 'check' against
// it; returns the exit code (0 as declared, 1 not). msdm::InputError when 'file' cannot be
// checked or 'check' cannot be read.
int run_report_schema(const std::string& file, const std::filesystem::path& check);

} // namespace msdm::validation
