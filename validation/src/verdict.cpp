#include "msdm_validation/verdict.hpp"

namespace msdm::validation {

const char* verdict_name(Verdict v) {
  switch (v) {
  case Verdict::holds:
    return "holds";
  case Verdict::does_not_hold:
    return "does not hold";
  case Verdict::unresolved:
    return "unresolved";
  default:
    return "untestable";
  }
}

} // namespace msdm::validation
