#include "report/cairo_info.h"

#include <cairo.h>

namespace fracmap::report {

std::string cairo_version() { return cairo_version_string(); }

}  // namespace fracmap::report
