#pragma once
// Where the tools find their shipped inputs (cases/, validation/*.toml) when a default path is
// not there relative to the working directory: next to an installed tool, <prefix>/share/msdm
// (cmake --install puts them there); for a tool run from its build tree, the source tree it was
// built from. So `msdm-validate figures` works from any folder, and a checkout (or a copy of
// its inputs, as the docs' command test makes) still uses its own files first.

#include <string>

namespace msdm {

// The data folder of this tool: <exe>/../share/msdm when it holds validation/, else the
// source tree of the build. Empty when neither exists.
std::string data_dir();

// 'relative' itself when it exists from the working directory, else data_dir()/relative when
// that exists, else 'relative' unchanged (so the error names the path that was asked for).
std::string shipped_file(const std::string& relative);

} // namespace msdm
