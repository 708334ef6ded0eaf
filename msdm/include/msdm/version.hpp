#pragma once
// The toolkit's version with the commit the build was configured from, e.g. "0.1.0+2ff33f7c1a2b"
// (msdm/src/version.cpp.in): printed by --version and recorded in every summary.json. One
// generated source holds it, so a new commit recompiles one file, not every file.

namespace msdm {
const char* version();
} // namespace msdm

#define MSDM_VERSION (::msdm::version())
