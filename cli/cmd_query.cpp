// `fracmap query [--db PATH] [--format table|csv|json] "SQL"`: one read-only
// SQL statement; anything that would write is refused (exit 2).
#include <map>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/query.h"

namespace fracmap::cli {

void add_query(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    db::Format format = db::Format::table;
    std::string sql;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("query", "Run one read-only SQL statement on the database");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  const std::map<std::string, db::Format> formats = {
      {"table", db::Format::table}, {"csv", db::Format::csv}, {"json", db::Format::json}};
  cmd->add_option("--format", args->format, "Output format: table, csv or json")
      ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case));
  cmd->add_option("sql", args->sql, "The SQL statement (SELECT, read-only PRAGMA, ...)")
      ->required();
  cmd->callback([args, &outcome] {
    with_db_errors([&] {
      db::QueryResult r = db::run_query(args->db, args->sql);
      fmt::print("{}", db::format_result(r, args->format));
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
