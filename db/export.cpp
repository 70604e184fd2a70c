#include "db/export.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "db/query.h"
#include "db/schema.h"

namespace fracmap::db {

std::vector<std::string> export_csv(const std::string& db_path, const std::string& dir) {
  // Fixed SQL, so no authorizer (it would refuse BEGIN); still read-only.
  Connection db = open_read_only(db_path);
  db.exec("PRAGMA query_only = ON");
  struct Table {
    const char* file;
    const char* sql;
  };
  static constexpr Table kTables[] = {
      {"runs.csv", "SELECT * FROM runs ORDER BY run_id"},
      {"run_results.csv", "SELECT * FROM run_results ORDER BY run_id"},
      {"outcomes.csv", "SELECT * FROM outcomes ORDER BY run_id, prefracture"},
      {"events.csv", "SELECT * FROM events ORDER BY run_id, seq"},
  };
  // Read everything first, in one snapshot, so the files agree with each other.
  std::vector<std::string> texts;
  db.exec("BEGIN");
  try {
    for (const Table& t : kTables) texts.push_back(format_csv(run_query(db, t.sql)));
  } catch (...) {
    db.exec("COMMIT");
    throw;
  }
  db.exec("COMMIT");

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("cannot create directory '{}': {}", dir, ec.message()));
  std::vector<std::string> written;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    std::string path = (std::filesystem::path(dir) / kTables[i].file).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << texts[i];
    out.close();
    if (!out) throw Error(fmt::format("cannot write '{}'", path));
    written.push_back(path);
  }
  return written;
}

}  // namespace fracmap::db
