#include "db/export.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "db/query.h"
#include "db/scene_json.h"
#include "db/schema.h"

namespace fracmap::db {

std::string sql_literal(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

namespace {

// A JSON path step for a key: "a" with quotes escaped, inside a SQL literal.
std::string path_step(const std::string& key) {
  std::string out = "\"";
  for (char c : key) out += c == '\'' ? std::string("''") : c == '"' ? std::string("\\\"") : std::string(1, c);
  return out + "\"";
}
std::string ident(const std::string& name) {
  std::string out = "\"";
  for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// `, json_extract(JSON, '$."a"') AS "axis a"` for each axis of the selection
// (empty where a row lacks it). An axis whose values are tables (stress_MPa =
// { sigma_H, sigma_h }) gives a column per key, "axis stress_MPa.sigma_H", so
// no cell holds JSON.
std::string axis_columns(Connection& db, const std::string& json, const std::string& study,
                         bool with_seed) {
  const std::string of_study = study.empty() ? "" : " AND a.study = " + sql_literal(study);
  std::string sql;
  const auto axes =
      run_query(db, "SELECT DISTINCT axis FROM point_axes a WHERE 1" + of_study + " ORDER BY axis");
  for (const auto& row : axes.rows) {
    const std::string axis = std::get<std::string>(row[0]);
    if (!with_seed && axis == "seed") continue;
    const auto keys = run_query(
        db, "SELECT DISTINCT k.key FROM point_axes a, json_each(CASE WHEN json_valid(a.value) THEN "
            "CASE WHEN json_type(a.value) = 'object' THEN a.value END END) k WHERE a.axis = " +
                sql_literal(axis) + of_study + " ORDER BY k.key");
    if (keys.rows.empty()) {
      sql += fmt::format(", json_extract({}, '$.{}') AS {}", json, path_step(axis), ident("axis " + axis));
    }
    for (const auto& k : keys.rows) {
      const std::string key = std::get<std::string>(k[0]);
      sql += fmt::format(", json_extract({}, '$.{}.{}') AS {}", json, path_step(axis), path_step(key),
                         ident("axis " + axis + "." + key));
    }
  }
  return sql;
}

bool has_table(Connection& db, const char* name) {
  return !run_query(db, fmt::format("SELECT 1 FROM sqlite_master WHERE name = '{}'", name))
              .rows.empty();
}

}  // namespace

std::vector<std::string> export_csv(const std::string& db_path, const std::string& dir,
                                    const std::string& study) {
  // Fixed SQL, so no authorizer (it would refuse BEGIN); still read-only.
  Connection db = open_read_only(db_path);
  db.exec("PRAGMA query_only = ON");
  struct Table {
    std::string file, sql;
  };
  std::vector<std::string> files;
  // Read everything first, in one snapshot, so the files agree with each other.
  std::vector<std::string> texts;
  db.exec("BEGIN");
  try {
    const std::string lit = sql_literal(study);
    if (!study.empty() &&
        run_query(db, "SELECT 1 FROM studies WHERE name = " + lit).rows.empty()) {
      std::string names;
      for (const auto& row : run_query(db, "SELECT name FROM studies ORDER BY name").rows) {
        names += (names.empty() ? "" : ", ") + std::get<std::string>(row[0]);
      }
      throw ExportError(fmt::format("study '{}' is not in '{}'; {}", study, db_path,
                                    names.empty() ? std::string("it holds no study")
                                                  : "its studies: " + names));
    }
    // Filters: a study's rows, and the runs of its points.
    const std::string by_study = study.empty() ? "" : " WHERE study = " + lit;
    const std::string of_study = study.empty() ? "" : " WHERE p.study = " + lit;
    const std::string runs_where =
        study.empty() ? "" : " WHERE run_id IN (SELECT run_id FROM points WHERE study = " + lit + ")";

    const std::string points_sql =
        fmt::format("SELECT p.study, p.idx AS point, p.cell, "
                    "CAST(json_extract(r.scene_json, '{}') AS INTEGER) AS seed, p.run_id, r.status{} "
                    "FROM points p JOIN runs r ON r.run_id = p.run_id{} ORDER BY p.study, p.idx",
                    scene_json::kSeed, axis_columns(db, "p.axes_json", study, true), of_study);
    // The map with a column per study axis.
    const std::string map_sql =
        "SELECT m.*" + axis_columns(db, "p.axes_json", study, true) +
        " FROM interaction_map m JOIN points p ON p.study = m.study AND p.idx = m.point" +
        (study.empty() ? "" : " WHERE m.study = " + lit) + " ORDER BY m.study, m.point, m.prefracture";
    const std::string cells_sql = "SELECT c.*" + axis_columns(db, "c.axes_json", study, false) +
                                  " FROM interaction_cells c" +
                                  (study.empty() ? "" : " WHERE c.study = " + lit) +
                                  " ORDER BY c.study, c.cell, c.prefracture";
    std::vector<Table> tables = {
        {"runs.csv", "SELECT * FROM runs" + runs_where + " ORDER BY run_id"},
        {"run_results.csv", "SELECT * FROM run_results" + runs_where + " ORDER BY run_id"},
        {"outcomes.csv", "SELECT * FROM outcomes" + runs_where + " ORDER BY run_id, prefracture"},
        {"points.csv", points_sql},
        {"map.csv", map_sql},
        {"cells.csv", cells_sql},
        {"timeseries.csv", "SELECT * FROM timeseries" + runs_where + " ORDER BY run_id, seq"},
        {"cracks.csv", "SELECT * FROM cracks" + runs_where + " ORDER BY run_id, seq"},
        {"events.csv", "SELECT * FROM events" + runs_where + " ORDER BY run_id, seq"},
    };
    // The field tables (schema 7) when the selection has field results.
    if (has_table(db, "field_results") &&
        !run_query(db, "SELECT 1 FROM field_results" + runs_where + " LIMIT 1").rows.empty()) {
      tables.push_back({"field_results.csv", "SELECT * FROM field_results" + runs_where + " ORDER BY run_id"});
      tables.push_back({"field_magnitudes.csv",
                        "SELECT * FROM field_magnitudes" + runs_where + " ORDER BY run_id, bin"});
      tables.push_back({"field_runs.csv", "SELECT * FROM field_runs" + by_study + " ORDER BY study, point"});
    }
    for (const Table& t : tables) {
      files.push_back(t.file);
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
