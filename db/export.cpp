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
  std::vector<std::string> files;
  // Read everything first, in one snapshot, so the files agree with each other.
  std::vector<std::string> texts;
  db.exec("BEGIN");
  try {
    // The map with a column per study axis (empty where a study lacks it).
    std::string map_sql = "SELECT m.*";
    for (const auto& row : run_query(db, "SELECT DISTINCT axis FROM point_axes ORDER BY axis").rows) {
      const std::string axis = std::get<std::string>(row[0]);
      std::string ident, literal;
      for (char c : axis) {
        ident += c == '"' ? std::string("\"\"") : std::string(1, c);
        literal += c == '\'' ? std::string("''") : c == '"' ? std::string("\\\"") : std::string(1, c);
      }
      map_sql += fmt::format(", json_extract(p.axes_json, '$.\"{}\"') AS \"axis {}\"", literal, ident);
    }
    map_sql += " FROM interaction_map m JOIN points p ON p.study = m.study AND p.idx = m.point "
               "ORDER BY m.study, m.point, m.prefracture";
    const Table tables[] = {
        {"runs.csv", "SELECT * FROM runs ORDER BY run_id"},
        {"run_results.csv", "SELECT * FROM run_results ORDER BY run_id"},
        {"outcomes.csv", "SELECT * FROM outcomes ORDER BY run_id, prefracture"},
        {"events.csv", "SELECT * FROM events ORDER BY run_id, seq"},
        {"map.csv", map_sql.c_str()},
        {"cells.csv", "SELECT * FROM interaction_cells ORDER BY study, cell, prefracture"},
    };
    for (const Table& t : tables) {
      files.emplace_back(t.file);
      texts.push_back(format_csv(run_query(db, t.sql)));
    }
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
    std::string path = (std::filesystem::path(dir) / files[i]).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << texts[i];
    out.close();
    if (!out) throw Error(fmt::format("cannot write '{}'", path));
    written.push_back(path);
  }
  return written;
}

}  // namespace fracmap::db
