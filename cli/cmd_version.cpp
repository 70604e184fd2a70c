#include <fmt/format.h>

#include <CLI/Version.hpp>

#include "cli/commands.h"
#include "db/sqlite_info.h"
#include "report/cairo_info.h"
#include "studies/build_info.h"

namespace fracmap::cli {

void print_version() {
  study::BuildInfo b = study::build_info();
  fmt::print("fracmap {}\n", b.version);
  fmt::print("model      {}\n", b.model_version);
  fmt::print("commit     {}\n", b.git_commit);
  fmt::print("compiler   {} ({})\n", b.compiler, b.build_type);
  b.libraries.emplace_back("SQLite", db::sqlite_version());
  b.libraries.emplace_back("CLI11", CLI11_VERSION);
  b.libraries.emplace_back("cairo", report::cairo_version());
  for (const auto& [name, version] : b.libraries) {
    fmt::print("{:<10} {}\n", name, version);
  }
}

}  // namespace fracmap::cli
