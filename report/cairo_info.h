#pragma once
#include <string>

namespace fracmap::report {

// Version of the cairo library linked at run time (PNG figures).
std::string cairo_version();

}  // namespace fracmap::report
