#pragma once
// The tools' exit codes, in one place (msdm, msdm-fem, msdm-validate): 0 success, 1 the run
// failed (no convergence, a failed regression gate, an I/O error), 2 bad input (an
// InputError: nothing was written).

#include <functional>

namespace msdm {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

// Runs a tool's body and maps what escapes it: an InputError prints "<tool>: error: ..." and
// gives 2, another exception "<tool>: failed: ..." and 1. 'say_errors' false keeps the bad-input
// message quiet (the FEM's ranks other than 0, which would print it once each).
int run_tool(const char* tool, const std::function<int()>& body, bool say_errors = true);

} // namespace msdm
