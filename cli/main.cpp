// The `fracmap` command: parses the command line, runs one subcommand, and
// turns failures into one line on stderr and an exit code (0, 1 or 2).
#include <exception>

#include <fmt/format.h>

#include "cli/commands.h"
#include "studies/diagnostics.h"

int main(int argc, char** argv) {
  using namespace fracmap::cli;
  CLI::App app{
      "fracmap: maps how a hydraulic fracture interacts with a natural fracture\n"
      "(cross, dilate or arrest) with a coupled bonded-particle model.",
      "fracmap"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version,
               "Print the version, git commit, compiler and linked libraries");

  Outcome outcome;
  // Subcommands register here, one line each.
  add_query(app, outcome);
  add_status(app, outcome);
  add_export(app, outcome);
  add_report(app, outcome);
  add_classify(app, outcome);
  add_validate(app, outcome);
  add_expand(app, outcome);
  add_run(app, outcome);
  add_labtest(app, outcome);
  add_calibrate(app, outcome);
  add_scene(app, outcome);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  } catch (const fracmap::study::InputError& e) {
    for (const auto& d : e.diagnostics()) fmt::print(stderr, "{}\n", d.str());
    return kExitUsage;
  } catch (const UsageError& e) {
    fmt::print(stderr, "fracmap: error: {}\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "fracmap: error: {}\n", e.what());
    return kExitRuntime;
  }
  if (show_version) {
    print_version();
    return kExitOk;
  }
  if (app.get_subcommands().empty()) {
    fmt::print(stderr, "{}", app.help());
    return kExitUsage;
  }
  return outcome.exit_code;
}
