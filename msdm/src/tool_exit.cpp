#include "msdm/tool_exit.hpp"

#include "msdm/input_error.hpp"

#include <fmt/format.h>

namespace msdm {

int run_tool(const char* tool, const std::function<int()>& body, bool say_errors) {
  try {
    return body();
  } catch (const InputError& e) {
    if (say_errors)
      fmt::print(stderr, "{}: error: {}\n", tool, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: failed: {}\n", tool, e.what());
    return kExitFailed;
  }
}

} // namespace msdm
