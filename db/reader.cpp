#include "db/reader.h"

#include <sqlite3.h>

#include <fmt/format.h>

#include "db/json_text.h"
#include "db/scene_json.h"
#include "db/schema.h"

namespace fracmap::db {

namespace {

std::size_t status_index(const std::string& s) {
  std::optional<RunStatus> r = parse_run_status(s);
  if (!r) throw Error(fmt::format("unknown run status '{}' in database", s));
  return static_cast<std::size_t>(*r);
}

// A read transaction, so several statements see the same snapshot.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& db) : db_(db) { db_.exec("BEGIN"); }
  ~ReadTransaction() { sqlite3_exec(db_.handle(), "COMMIT", nullptr, nullptr, nullptr); }
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  Connection& db_;
};

}  // namespace

Reader::Reader(const std::string& path) : db_(open_read_only(path)) {}

StatusReport Reader::status() {
  StatusReport report;
  ReadTransaction tx(db_);
  Statement totals(db_, "SELECT status, count(*) FROM runs GROUP BY status");
  while (totals.step()) {
    report.runs[status_index(totals.column_text(0))] = totals.column_int(1);
  }
  Statement studies(db_,
                    "SELECT s.name, (SELECT count(*) FROM points p WHERE p.study = s.name) "
                    "FROM studies s ORDER BY s.name");
  while (studies.step()) {
    report.studies.push_back({studies.column_text(0), {}, studies.column_int(1)});
  }
  Statement per(db_,
                "SELECT p.study, r.status, count(DISTINCT r.run_id) FROM points p "
                "JOIN runs r ON r.run_id = p.run_id GROUP BY p.study, r.status");
  while (per.step()) {
    std::string name = per.column_text(0);
    for (StudyProgress& s : report.studies) {
      if (s.study == name) s.counts[status_index(per.column_text(1))] = per.column_int(2);
    }
  }
  return report;
}

std::vector<std::string> Reader::runs_with_status(RunStatus s) {
  Statement q(db_, "SELECT run_id FROM runs WHERE status = ?1 ORDER BY run_id");
  q.bind(1, to_string(s));
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.column_text(0));
  return out;
}

std::vector<std::string> Reader::done_among(const std::vector<std::string>& run_ids) {
  // The ids travel as one JSON array: a single statement, no temp table.
  std::string array = "[";
  for (std::size_t i = 0; i < run_ids.size(); ++i) {
    if (i) array += ",";
    array += json_quote(run_ids[i]);
  }
  array += "]";
  Statement q(db_,
              "SELECT j.value FROM json_each(?1) j JOIN runs r ON r.run_id = j.value "
              "WHERE r.status = 'done' ORDER BY j.key");
  q.bind(1, array);
  std::vector<std::string> out;
  while (q.step()) out.push_back(q.column_text(0));
  return out;
}

std::optional<RunStatus> Reader::run_status(const std::string& run_id) {
  Statement q(db_, "SELECT status FROM runs WHERE run_id = ?1");
  q.bind(1, run_id);
  if (!q.step()) return std::nullopt;
  return parse_run_status(q.column_text(0));
}

namespace {
// A file from before cells (schema 4) has no numbering to read; the writer
// migrates it on first write.
bool has_cells(Connection& db) {
  return db.query_int("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'cells'") > 0;
}
}  // namespace

StudyNumbering Reader::numbering(const std::string& study) {
  StudyNumbering n;
  ReadTransaction tx(db_);
  if (!has_cells(db_)) return n;
  Statement pts(db_, fmt::format("SELECT p.idx, p.cell, CAST(json_extract(r.scene_json, '{}') AS "
                                 "INTEGER), p.run_id FROM points p JOIN runs r ON r.run_id = p.run_id "
                                 "WHERE p.study = ?1 ORDER BY p.idx",
                                 scene_json::kSeed));
  pts.bind(1, study);
  while (pts.step()) {
    n.points.push_back({pts.column_int(0), pts.column_int(1), pts.column_int(2), pts.column_text(3)});
  }
  Statement nums(db_, "SELECT run_id, point FROM point_numbers WHERE study = ?1");
  nums.bind(1, study);
  while (nums.step()) n.point_of_run[nums.column_text(0)] = nums.column_int(1);
  Statement next(db_, "SELECT (SELECT COALESCE(max(point) + 1, 0) FROM point_numbers WHERE study = ?1), "
                      "(SELECT COALESCE(max(cell) + 1, 0) FROM cells WHERE study = ?1)");
  next.bind(1, study);
  if (next.step()) {
    n.next_point = next.column_int(0);
    n.next_cell = next.column_int(1);
  }
  return n;
}

std::vector<std::optional<std::int64_t>> Reader::cells_of_scenes(
    const std::string& study, const std::vector<std::string>& scenes) {
  ReadTransaction tx(db_);
  if (!has_cells(db_)) return std::vector<std::optional<std::int64_t>>(scenes.size());
  Statement s(db_, fmt::format("SELECT cell FROM cells WHERE study = ?1 AND "
                               "cell_key = json_remove(?2, '{}')",
                               scene_json::kSeed));
  std::vector<std::optional<std::int64_t>> out;
  out.reserve(scenes.size());
  for (const std::string& scene : scenes) {
    s.bind(1, study).bind(2, scene);
    out.push_back(s.step() ? std::optional(s.column_int(0)) : std::nullopt);
    s.reset();
  }
  return out;
}

}  // namespace fracmap::db
