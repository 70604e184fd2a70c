#include "db/merge.h"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include <fmt/format.h>

#include "db/schema.h"
#include "db/sqlite.h"

namespace fracmap::db {

namespace {

// Column names of a main-database table, as "a, b, c" (same schema version on
// both sides, so the shard's columns are the same).
std::string columns_of(Connection& db, const char* table,
                       std::initializer_list<std::string_view> except = {}) {
  Statement s(db, fmt::format("SELECT name FROM pragma_table_info('{}', 'main') ORDER BY cid", table));
  std::string out;
  while (s.step()) {
    std::string name = s.column_text(0);
    if (std::find(except.begin(), except.end(), name) != except.end()) continue;
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

// Runs one statement with ?1 bound to `id`; returns the first column of its
// first row as an integer (0 when it returns no row).
std::int64_t run_with(Connection& db, const std::string& sql, const std::string& id) {
  Statement s(db, sql);
  s.bind(1, id);
  const std::int64_t v = s.step() ? s.column_int(0) : 0;
  return v;
}

// The run's own columns that are results, not provenance.
constexpr const char* kRunResultColumns = "status, simulated_time_s, steps, particles, model_version";

class ShardMerger {
 public:
  ShardMerger(Connection& db, const std::string& model_version)
      : db_(db), model_version_(model_version) {
    for (const char* t : kRunRowTables) columns_.emplace_back(columns_of(db_, t));
    runs_update_ = columns_of(db_, "runs", {"run_id", "scene_json", "created_utc", "study_text_id"});
    points_ = columns_of(db_, "points");
  }

  void merge(ShardMerge& out) {
    refuse_other_model_version();
    std::vector<std::string> copy;
    {
      Statement s(db_,
                  "SELECT s.run_id, m.status FROM shard.runs s LEFT JOIN main.runs m "
                  "ON m.run_id = s.run_id WHERE s.status = 'done' ORDER BY s.run_id");
      while (s.step()) {
        std::string id = s.column_text(0);
        if (!s.column_is_null(1) && s.column_text(1) == "done") {
          if (same_results(id)) {
            ++out.skipped;
          } else {
            out.conflicts.push_back(id);
          }
        } else {
          copy.push_back(std::move(id));
        }
      }
    }
    out.not_done = static_cast<std::size_t>(
        db_.query_int("SELECT count(*) FROM shard.runs WHERE status <> 'done'"));
    if (!out.conflicts.empty()) {
      throw Error(fmt::format(
          "{} run(s) done in both with different results, first {} (same run id, so the same "
          "scene and model version: one side was not made by this model, or was altered)",
          out.conflicts.size(), out.conflicts.front()));
    }
    copy_new_studies(out);
    for (const std::string& id : copy) copy_run(id);
    out.merged = copy.size();
  }

 private:
  void refuse_other_model_version() {
    Statement s(db_,
                "SELECT model_version, count(*) FROM shard.runs WHERE status = 'done' AND "
                "model_version IS NOT ?1 GROUP BY model_version ORDER BY model_version");
    s.bind(1, model_version_);
    if (s.step()) {
      throw Error(fmt::format("{} done run(s) of model version '{}'; this fracmap is model "
                              "version '{}' (merge it with the fracmap that made it)",
                              s.column_int(1), s.column_is_null(0) ? "" : s.column_text(0),
                              model_version_));
    }
  }

  // Every result row equal on both sides (EXCEPT both ways: NULLs compare
  // equal, floats bit for bit).
  bool same_results(const std::string& id) {
    auto differs = [&](const char* table, const std::string& cols) {
      const std::string a = fmt::format("SELECT {} FROM shard.{} WHERE run_id = ?1", cols, table);
      const std::string b = fmt::format("SELECT {} FROM main.{} WHERE run_id = ?1", cols, table);
      return run_with(db_, fmt::format("SELECT EXISTS ({0} EXCEPT {1}) OR EXISTS ({1} EXCEPT {0})",
                                       a, b),
                      id) != 0;
    };
    if (differs("runs", kRunResultColumns)) return false;
    for (std::size_t k = 0; k < kRunRowTables.size(); ++k) {
      if (differs(kRunRowTables[k], columns_[k])) return false;
    }
    return true;
  }

  void copy_new_studies(ShardMerge& out) {
    Statement s(db_,
                "SELECT name FROM shard.studies WHERE name NOT IN (SELECT name FROM main.studies) "
                "ORDER BY name");
    std::vector<std::string> names;
    while (s.step()) names.push_back(s.column_text(0));
    for (const std::string& name : names) {
      run_with(db_,
               "INSERT INTO main.study_texts(text) SELECT t.text FROM shard.study_texts t "
               "JOIN shard.studies s ON s.text_id = t.text_id WHERE s.name = ?1 "
               "ON CONFLICT(text) DO NOTHING",
               name);
      // Its scene file's text likewise (schema 8; NULL for a preset).
      run_with(db_,
               "INSERT INTO main.study_texts(text) SELECT t.text FROM shard.study_texts t "
               "JOIN shard.studies s ON s.scene_text_id = t.text_id WHERE s.name = ?1 "
               "ON CONFLICT(text) DO NOTHING",
               name);
      run_with(db_,
               "INSERT INTO main.studies(name, text_id, scene_text_id, created_utc, updated_utc) "
               "SELECT s.name, m.text_id, (SELECT ms.text_id FROM shard.study_texts st "
               "JOIN main.study_texts ms ON ms.text = st.text WHERE st.text_id = s.scene_text_id), "
               "s.created_utc, s.updated_utc FROM shard.studies s "
               "JOIN shard.study_texts t ON t.text_id = s.text_id "
               "JOIN main.study_texts m ON m.text = t.text WHERE s.name = ?1",
               name);
      // The study's runs exist before its points refer to them; those not
      // done in the shard are pending here.
      run_with(db_,
               "INSERT INTO main.runs(run_id, scene_json, status, created_utc) "
               "SELECT r.run_id, r.scene_json, 'pending', r.created_utc FROM shard.runs r "
               "WHERE r.run_id IN (SELECT run_id FROM shard.points WHERE study = ?1) "
               "ON CONFLICT(run_id) DO NOTHING",
               name);
      // Its numbering first: points refer to their cells (docs/decisions/0019).
      run_with(db_, "INSERT INTO main.cells SELECT * FROM shard.cells WHERE study = ?1", name);
      run_with(db_,
               "INSERT INTO main.point_numbers SELECT * FROM shard.point_numbers WHERE study = ?1",
               name);
      run_with(db_,
               fmt::format("INSERT INTO main.points({0}) SELECT {0} FROM shard.points "
                           "WHERE study = ?1",
                           points_),
               name);
      out.studies.push_back(name);
    }
  }

  void copy_run(const std::string& id) {
    run_with(db_,
             "INSERT INTO main.runs(run_id, scene_json, created_utc) "
             "SELECT run_id, scene_json, created_utc FROM shard.runs WHERE run_id = ?1 "
             "ON CONFLICT(run_id) DO NOTHING",
             id);
    // The study text the run ran under, by content (text ids are per file).
    run_with(db_,
             "INSERT INTO main.study_texts(text) SELECT t.text FROM shard.study_texts t "
             "JOIN shard.runs r ON r.study_text_id = t.text_id WHERE r.run_id = ?1 "
             "ON CONFLICT(text) DO NOTHING",
             id);
    run_with(db_,
             fmt::format("UPDATE main.runs SET ({0}) = (SELECT {0} FROM shard.runs WHERE run_id = ?1), "
                         "study_text_id = (SELECT m.text_id FROM shard.runs r "
                         "JOIN shard.study_texts t ON t.text_id = r.study_text_id "
                         "JOIN main.study_texts m ON m.text = t.text WHERE r.run_id = ?1) "
                         "WHERE run_id = ?1",
                         runs_update_),
             id);
    for (std::size_t k = 0; k < kRunRowTables.size(); ++k) {
      run_with(db_, fmt::format("DELETE FROM main.{} WHERE run_id = ?1", kRunRowTables[k]), id);
      run_with(db_,
               fmt::format("INSERT INTO main.{0}({1}) SELECT {1} FROM shard.{0} WHERE run_id = ?1",
                           kRunRowTables[k], columns_[k]),
               id);
    }
  }

  Connection& db_;
  const std::string& model_version_;
  std::vector<std::string> columns_;  // per kRunRowTables entry
  std::string runs_update_, points_;
};

// Why a shard cannot be read as one of ours at this schema version; empty: it can.
std::string check_shard(const std::string& shard, const std::string& main_db) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(shard, ec)) return "not found";
  if (std::filesystem::equivalent(shard, main_db, ec)) return "it is the main database";
  try {
    Connection c = open_read_only(shard);
    const std::int64_t v = c.query_int("PRAGMA user_version");
    if (v != schema_version()) {
      return fmt::format("schema version {}, this fracmap writes {} (merge it with the fracmap "
                         "that made it)",
                         v, schema_version());
    }
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

std::size_t MergeSummary::merged() const {
  return std::accumulate(shards.begin(), shards.end(), std::size_t{0},
                         [](std::size_t n, const ShardMerge& s) { return n + s.merged; });
}

std::size_t MergeSummary::skipped() const {
  return std::accumulate(shards.begin(), shards.end(), std::size_t{0},
                         [](std::size_t n, const ShardMerge& s) { return n + s.skipped; });
}

std::size_t MergeSummary::refused() const {
  return static_cast<std::size_t>(
      std::count_if(shards.begin(), shards.end(), [](const ShardMerge& s) { return s.refused; }));
}

MergeSummary merge_shards(const std::string& main_db, const std::vector<std::string>& shards,
                          const std::string& model_version) {
  Connection db = open_for_write(main_db);
  MergeSummary summary;
  for (const std::string& shard : shards) {
    ShardMerge out;
    out.shard = shard;
    out.reason = check_shard(shard, main_db);
    if (!out.reason.empty()) {
      out.refused = true;
      summary.shards.push_back(std::move(out));
      continue;
    }
    bool attached = false;
    try {
      {
        Statement attach(db, "ATTACH DATABASE ?1 AS shard");
        attach.bind(1, shard);
        attach.step();
        attached = true;
      }
      db.exec("BEGIN IMMEDIATE");
      try {
        ShardMerger merger(db, model_version);
        merger.merge(out);
        db.exec("COMMIT");
      } catch (...) {
        sqlite3_exec(db.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    } catch (const Error& e) {
      out = ShardMerge{shard, true, e.what(), 0, 0, out.not_done, {}, std::move(out.conflicts)};
    }
    if (attached) db.exec("DETACH DATABASE shard");
    summary.shards.push_back(std::move(out));
  }
  return summary;
}

}  // namespace fracmap::db
