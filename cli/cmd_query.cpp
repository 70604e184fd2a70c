// `fracmap query [--db PATH] [--format table|csv|json] [--max-rows N]
// [--timeout S] ("SQL" | -f FILE | -)`: one read-only SQL statement; anything
// that would write is refused (exit 2). Rows stream to the output as they
// come (csv, json); the query is bounded in rows, wall time and memory.
#include <sqlite3.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/query.h"

namespace fracmap::cli {

namespace {

// SQLite's whole heap for a query (sqlite3_hard_heap_limit64): a sort or a
// recursive CTE that needs more fails with "out of memory", not bad_alloc.
constexpr sqlite3_int64 kQueryHeapBytes = sqlite3_int64{1} << 30;

std::string read_sql(const std::string& sql, const std::string& file) {
  if (!file.empty() && !sql.empty()) throw UsageError("give the SQL either as an argument or with -f, not both");
  if (file.empty() && sql.empty()) throw UsageError("no SQL: give a statement, -f FILE, or - to read standard input");
  if (file.empty() && sql != "-") return sql;
  std::ostringstream text;
  if (file.empty() || file == "-") {
    text << std::cin.rdbuf();
    if (std::cin.bad()) throw UsageError("cannot read the SQL from standard input");
    return text.str();
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UsageError(fmt::format("{}: cannot open the SQL file", file));
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void add_query(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    db::Format format = db::Format::table;
    std::string sql;
    std::string file;
    std::uint64_t max_rows = 1000000;
    double timeout_s = 300.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("query", "Run one read-only SQL statement on the database");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  const std::map<std::string, db::Format> formats = {
      {"table", db::Format::table}, {"csv", db::Format::csv}, {"json", db::Format::json}};
  cmd->add_option("--format", args->format, "Output format: table, csv or json")
      ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case));
  cmd->add_option("--max-rows", args->max_rows,
                  "Stop after this many rows and say so on stderr (0: no limit)")
      ->capture_default_str();
  cmd->add_option("--timeout", args->timeout_s, "Stop the query after this many seconds (0: no limit)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("-f,--file", args->file, "Read the SQL from this file ('-': standard input)");
  cmd->add_option("sql", args->sql, "The SQL statement (SELECT, read-only PRAGMA, ...); '-' reads standard input");
  cmd->callback([args, &outcome] {
    const std::string sql = read_sql(args->sql, args->file);
    with_db_errors([&] {
      sqlite3_hard_heap_limit64(kQueryHeapBytes);
      db::Connection db = db::open_guarded(args->db);
      if (db.immutable()) note_immutable(args->db);
      db::FormattedSink sink(args->format,
                             [](std::string_view text) { std::fwrite(text.data(), 1, text.size(), stdout); });
      db::QueryLimits limits;
      limits.max_rows = args->max_rows;
      limits.timeout_s = args->timeout_s;
      const db::QueryStats stats = db::stream_query(db, sql, limits, sink);
      sink.finish();
      if (stats.truncated) {
        std::fflush(stdout);
        // Not fmt::print: a stderr that cannot be written must not throw.
        const std::string note =
            fmt::format("fracmap query: stopped at {} rows (--max-rows); more rows were left\n", stats.rows);
        std::fwrite(note.data(), 1, note.size(), stderr);
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
