#pragma once
// The verdict words used everywhere: the wear suite, the figures, the ladder and the README
// (their meaning: docs/validation.md).

namespace msdm::validation {

enum class Verdict { does_not_hold = 0, holds = 1, unresolved = 2, untestable = 3 };
const char* verdict_name(Verdict v);

} // namespace msdm::validation
