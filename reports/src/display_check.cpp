// Whether VTK can render here. Kept apart: Xlib's macros (Bool, Status, ...) clash with VTK's
// headers.
#include "msdm_reports/field_report.hpp"

#include <X11/Xlib.h>
#include <cstdlib>

namespace msdm::reports {

bool can_render(std::string& why) {
  const char* d = std::getenv("DISPLAY");
  if (!d || !*d) {
    why = "no X display (DISPLAY is unset): run under xvfb-run to get the PNG figures";
    return false;
  }
  // VTK aborts the process when the display cannot be opened; ask X first.
  if (Display* x = XOpenDisplay(d)) {
    XCloseDisplay(x);
    return true;
  }
  why = std::string("DISPLAY=") + d +
        " is set but no X server answers there: unset it, or run under xvfb-run";
  return false;
}

bool display_is_broken(bool could_render) {
  const char* d = std::getenv("DISPLAY");
  return d && *d && !could_render;
}

} // namespace msdm::reports
