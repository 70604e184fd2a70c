// The `fracmap` command: parses the command line, runs one subcommand, and
// turns failures into one line on stderr and an exit code (0, 1 or 2).
#include <cstdio>
#include <exception>
#include <string_view>

#include <fmt/format.h>

#include "cli/commands.h"
#include "studies/diagnostics.h"

namespace {

// One message on stderr. A stream that cannot be written (a full disk,
// 2>/dev/full) loses the message but never turns the exit code into an
// abort.
void to_stderr(std::string_view text) noexcept {
  std::fwrite(text.data(), 1, text.size(), stderr);
  std::fflush(stderr);
}

// Output that could not be written (>/dev/full) is a failure, not exit 0.
int with_output_checked(int rc) noexcept {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    to_stderr("fracmap: error: the output could not be written (standard output)\n");
    return rc == fracmap::cli::kExitOk ? fracmap::cli::kExitRuntime : rc;
  }
  return rc;
}

}  // namespace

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
  add_compare(app, outcome);
  add_validate(app, outcome);
  add_expand(app, outcome);
  add_run(app, outcome);
  add_merge(app, outcome);
  add_slurm(app, outcome);
  add_labtest(app, outcome);
  add_calibrate(app, outcome);
  add_scene(app, outcome);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return with_output_checked(rc == 0 ? kExitOk : kExitUsage);
  } catch (const fracmap::study::InputError& e) {
    for (const auto& d : e.diagnostics()) to_stderr(d.str() + "\n");
    return with_output_checked(kExitUsage);
  } catch (const UsageError& e) {
    to_stderr(fmt::format("fracmap: error: {}\n", e.what()));
    return with_output_checked(kExitUsage);
  } catch (const std::exception& e) {
    to_stderr(fmt::format("fracmap: error: {}\n", e.what()));
    return with_output_checked(kExitRuntime);
  }
  try {
    if (show_version) {
      print_version();
      return with_output_checked(kExitOk);
    }
    if (app.get_subcommands().empty()) {
      to_stderr(app.help());
      return kExitUsage;
    }
  } catch (const std::exception& e) {
    to_stderr(fmt::format("fracmap: error: {}\n", e.what()));
    return kExitRuntime;
  }
  return with_output_checked(outcome.exit_code);
}
