// `fracmap status [--db PATH]`: runs per status, overall and per study. Reads
// a snapshot through a read-only connection, so it works while a study runs.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/reader.h"

namespace fracmap::cli {

namespace {

constexpr db::RunStatus kOrder[] = {db::RunStatus::done, db::RunStatus::running,
                                    db::RunStatus::pending, db::RunStatus::failed,
                                    db::RunStatus::interrupted};

std::int64_t total(const db::StatusCounts& c) {
  std::int64_t t = 0;
  for (std::int64_t n : c) t += n;
  return t;
}

void print_status(const db::StatusReport& r) {
  std::string line = fmt::format("runs: {}", total(r.runs));
  for (db::RunStatus s : kOrder) {
    line += fmt::format("  {} {}", db::to_string(s), r.runs[static_cast<std::size_t>(s)]);
  }
  fmt::print("{}\n", line);
  if (r.studies.empty()) return;
  std::size_t w = 5;
  for (const auto& s : r.studies) w = std::max(w, s.study.size());
  std::string header = fmt::format("{:<{}}  {:>6}", "study", w, "points");
  for (db::RunStatus s : kOrder) header += fmt::format("  {:>11}", db::to_string(s));
  fmt::print("{}\n", header);
  for (const auto& s : r.studies) {
    std::string row = fmt::format("{:<{}}  {:>6}", s.study, w, s.points);
    for (db::RunStatus st : kOrder) {
      row += fmt::format("  {:>11}", s.counts[static_cast<std::size_t>(st)]);
    }
    fmt::print("{}\n", row);
  }
}

}  // namespace

void add_status(CLI::App& app, Outcome& outcome) {
  auto db_path = std::make_shared<std::string>("fracmap.db");
  CLI::App* cmd = app.add_subcommand("status", "Count runs by status, overall and per study");
  cmd->add_option("--db", *db_path, "Database file")->capture_default_str();
  cmd->callback([db_path, &outcome] {
    with_db_errors([&] {
      db::Reader reader(*db_path);
      if (reader.immutable()) note_immutable(*db_path);
      print_status(reader.status());
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
