#pragma once
// The run folders' files whose columns or keys are declared in code (sweep.csv, passes.csv,
// history.csv, a rubber-wheel run's summary.json, the VTK files' arrays: lattice.vtu for
// lattice.vtu and final.vtu, frame.vtu for the movie frames): `msdm schema FILE` prints one as a
// Markdown table, docs/outputs.md holds them between schema marks, and the msdm_docs_schema test
// compares the two.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace msdm::runner {

const std::vector<std::string>& schema_files();
// Throws std::invalid_argument for a file not in schema_files().
std::string schema_markdown(std::string_view file);

// `msdm schema FILE --check WRITTEN`: WRITTEN against FILE's declaration (a rubber-wheel
// summary.json by the preset it records), one line per problem; the exit code (0 as declared,
// 1 not). msdm::InputError for a CSV or VTK FILE or a WRITTEN that is not JSON.
int check_written_file(std::string_view file, const std::filesystem::path& written);

} // namespace msdm::runner
