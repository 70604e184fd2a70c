#pragma once
// Subcommand registration. Each cmd_*.cpp adds one subcommand; main.cpp calls
// every add_* function and maps exceptions to exit codes.
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace fracmap::cli {

// Exit codes of the `fracmap` command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;  // the work could not be done
inline constexpr int kExitUsage = 2;    // bad command line or bad input file

// Thrown for bad input (command line or file); main prints it and exits 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Set by a subcommand's callback: the exit code of the run.
struct Outcome {
  int exit_code = kExitOk;
};

// "42s", "3m05s", "2h10m"; "--" for a negative or non-finite time (cmd_run.cpp).
std::string duration_text(double s);

// Prints the version block of `fracmap --version`.
void print_version();

// Database subcommands: query (read-only SQL), status, export --csv.
void add_query(CLI::App& app, Outcome& outcome);
void add_status(CLI::App& app, Outcome& outcome);
void add_export(CLI::App& app, Outcome& outcome);
// Report: fracmap report (HTML + SVG/PNG figures from the database).
void add_report(CLI::App& app, Outcome& outcome);
// classify: a study's stored runs classified again from their stored fields.
void add_classify(CLI::App& app, Outcome& outcome);
// compare: the cells that changed class between two studies (report/compare.h).
void add_compare(CLI::App& app, Outcome& outcome);

// Study subcommands: validate FILE, expand FILE (run list with run ids).
void add_validate(CLI::App& app, Outcome& outcome);
void add_expand(CLI::App& app, Outcome& outcome);
// run FILE: the study runner (studies/runner.h).
void add_run(CLI::App& app, Outcome& outcome);
// Beyond one machine: merge SHARD.db... (cmd_merge.cpp), slurm submit|status|resubmit.
void add_merge(CLI::App& app, Outcome& outcome);
void add_slurm(CLI::App& app, Outcome& outcome);

// Engine subcommands: labtest, calibrate.
void add_labtest(CLI::App& app, Outcome& outcome);
void add_calibrate(CLI::App& app, Outcome& outcome);
void add_scene(CLI::App& app, Outcome& outcome);

}  // namespace fracmap::cli
