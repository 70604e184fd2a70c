// `fracmap query` cannot write: every kind of writing statement is refused
// and the file's bytes stay the same. Also the output formats, the CSV
// export and the interaction_map view.
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "db/export.h"
#include "db/query.h"
#include "db/schema.h"
#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::file_hash;
using test::make_run;
using test::make_study;
using test::read_bytes;
using test::run_id_for;
using test::scene_json;
using test::TempDir;

// A database with a study of 6 points, 4 of them done, closed cleanly.
std::string make_db(const TempDir& dir) {
  std::string path = dir.file("q.db");
  Writer w(path);
  w.register_study(make_study("q", 6));
  for (std::int64_t i = 0; i < 4; ++i) w.write_run(make_run(run_id_for("q", i), i));
  w.close();
  return path;
}

// Hash of the database and of its WAL. A read-only connection to a WAL
// database may create an empty -wal (and the -shm index); an empty WAL holds
// no frames, so it counts the same as none. Any write would add frames.
std::string state_of(const std::string& path) {
  return file_hash(path) + " wal " + file_hash(path + "-wal");
}

TEST(DbQuery, RefusesEveryWritingStatementAndLeavesTheBytes) {
  TempDir dir;
  std::string path = make_db(dir);
  std::string other = dir.file("other.db");
  std::string vacuum_copy = dir.file("copy.db");
  const std::vector<std::string> writes = {
      "INSERT INTO runs(run_id, scene_json, created_utc) VALUES ('x', '{}', 'now')",
      "INSERT OR REPLACE INTO runs(run_id, scene_json, created_utc) VALUES ('x', '{}', 'now')",
      "REPLACE INTO studies(name, text_id, created_utc, updated_utc) VALUES ('q', 1, 'a', 'b')",
      "UPDATE runs SET status = 'failed'",
      "DELETE FROM cracks",
      "WITH d AS (SELECT 1) DELETE FROM runs",
      "DROP TABLE cracks",
      "DROP VIEW interaction_map",
      "DROP INDEX points_run_id",
      "CREATE TABLE t(a)",
      "CREATE TEMP TABLE t(a)",
      "CREATE INDEX i ON runs(host)",
      "CREATE VIEW v AS SELECT 1",
      "CREATE TRIGGER tr AFTER INSERT ON runs BEGIN SELECT 1; END",
      "ALTER TABLE runs ADD COLUMN z INTEGER",
      "ALTER TABLE runs RENAME TO runs2",
      "ATTACH DATABASE '" + other + "' AS o",
      "DETACH DATABASE main",
      "VACUUM",
      "VACUUM INTO '" + vacuum_copy + "'",
      "REINDEX",
      "ANALYZE",
      "PRAGMA user_version = 5",
      "PRAGMA user_version=5",
      "PRAGMA main.application_id = 1",
      "PRAGMA journal_mode = DELETE",
      "PRAGMA journal_mode=DELETE",
      "PRAGMA query_only = OFF",
      "PRAGMA writable_schema = ON",
      "PRAGMA foreign_keys = OFF",
      "PRAGMA wal_checkpoint(TRUNCATE)",
      "PRAGMA optimize",
      "PRAGMA incremental_vacuum",
      "BEGIN IMMEDIATE",
      "SAVEPOINT s",
      "SELECT 1; DELETE FROM runs",
      "SELECT 1; SELECT 2",
      "  -- a comment first\n  DELETE FROM runs  ",
  };
  std::string before = state_of(path);
  std::int64_t runs_before = test::count(path, "SELECT count(*) FROM runs");
  for (const std::string& sql : writes) {
    try {
      run_query(path, sql);
      ADD_FAILURE() << "not refused: " << sql;
    } catch (const QueryError& e) {
      EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << sql << ": " << e.what();
    }
    EXPECT_EQ(state_of(path), before) << "bytes changed by: " << sql;
  }
  EXPECT_FALSE(std::filesystem::exists(other));
  EXPECT_FALSE(std::filesystem::exists(vacuum_copy));
  EXPECT_EQ(test::count(path, "SELECT count(*) FROM runs"), runs_before);
  EXPECT_EQ(test::count(path, "PRAGMA user_version"), schema_version());
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(c.query_text("PRAGMA integrity_check"), "ok");
}

TEST(DbQuery, EachGuardRefusesOnItsOwn) {
  TempDir dir;
  std::string path = make_db(dir);
  std::string before = state_of(path);
  // Without the authorizer, query_only and the read-only open still refuse.
  {
    Connection c(path, SQLITE_OPEN_READONLY);
    EXPECT_THROW(c.exec("DELETE FROM cracks"), Error);
    EXPECT_THROW(c.exec("PRAGMA user_version = 9"), Error);
  }
  {
    Connection c(path, SQLITE_OPEN_READWRITE);
    c.exec("PRAGMA query_only = ON");
    EXPECT_THROW(c.exec("DELETE FROM cracks"), Error);
  }
  // sqlite3_stmt_readonly() flags the writes the authorizer also denies.
  {
    Connection c(path, SQLITE_OPEN_READONLY);
    for (const char* sql : {"DELETE FROM cracks", "PRAGMA user_version = 9", "VACUUM"}) {
      Statement s(c, sql);
      EXPECT_FALSE(sqlite3_stmt_readonly(s.handle())) << sql;
    }
    Statement s(c, "SELECT * FROM runs");
    EXPECT_TRUE(sqlite3_stmt_readonly(s.handle()));
  }
  EXPECT_EQ(state_of(path), before);
}

TEST(DbQuery, AllowsReads) {
  TempDir dir;
  std::string path = make_db(dir);
  std::string before = state_of(path);
  const std::vector<std::string> reads = {
      "SELECT count(*) FROM runs",
      "select * from interaction_map order by point",
      "SELECT * FROM runs JOIN outcomes USING (run_id)",
      "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 5) SELECT * FROM n",
      "SELECT json_extract(scene_json, '$.sigma_H') FROM runs",
      "PRAGMA table_info(runs)",
      "SELECT name FROM pragma_table_info('runs')",
      "SELECT value FROM json_each('[1, 2, 3]')",
      "SELECT r.run_id, j.key FROM runs r, json_each(r.scene_json) j LIMIT 3",
      "PRAGMA user_version",
      "PRAGMA application_id",
      "PRAGMA page_size",
      "PRAGMA integrity_check",
      "PRAGMA foreign_key_check",
      "EXPLAIN QUERY PLAN SELECT * FROM cracks WHERE run_id = 'x'",
      "-- leading comment\nSELECT 1; -- trailing comment",
      "SELECT 1;;  ",
  };
  for (const std::string& sql : reads) {
    EXPECT_NO_THROW(run_query(path, sql)) << sql;
  }
  EXPECT_EQ(state_of(path), before);
  QueryResult r = run_query(path, "SELECT status, count(*) AS n FROM runs GROUP BY status ORDER BY status");
  ASSERT_EQ(r.columns, (std::vector<std::string>{"status", "n"}));
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(std::get<std::string>(r.rows[0][0]), "done");
  EXPECT_EQ(std::get<std::int64_t>(r.rows[0][1]), 4);
  EXPECT_EQ(std::get<std::int64_t>(r.rows[1][1]), 2);
  QueryResult ic = run_query(path, "PRAGMA integrity_check");
  EXPECT_EQ(std::get<std::string>(ic.rows.at(0).at(0)), "ok");
}

// Rows stream to the sink one at a time and stop at max_rows; a statement
// past its wall time throws QueryTimeout; run_query collects everything.
TEST(DbQuery, StreamsRowsWithinItsLimits) {
  TempDir dir;
  std::string path = make_db(dir);
  Connection db = open_guarded(path);
  struct Count : RowSink {
    std::vector<std::string> names;
    std::int64_t last = 0, calls = 0;
    void columns(const std::vector<std::string>& n) override { names = n; }
    void row(const std::vector<Value>& v) override {
      last = std::get<std::int64_t>(v.at(0));
      ++calls;
    }
  };
  const std::string endless = "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) ";
  Count c;
  QueryLimits rows;
  rows.max_rows = 1000;
  QueryStats s = stream_query(db, endless + "SELECT i FROM n", rows, c);
  EXPECT_TRUE(s.truncated);
  EXPECT_EQ(s.rows, 1000u);
  EXPECT_EQ(c.calls, 1000);
  EXPECT_EQ(c.last, 1000);
  EXPECT_EQ(c.names, std::vector<std::string>{"i"});
  Count all;
  QueryStats fits = stream_query(db, "SELECT run_id IS NOT NULL FROM runs", rows, all);
  EXPECT_FALSE(fits.truncated);
  EXPECT_EQ(fits.rows, 6u);
  QueryLimits time;
  time.timeout_s = 0.2;
  Count none;
  EXPECT_THROW(stream_query(db, endless + "SELECT count(*) FROM n", time, none), QueryTimeout);
  // The connection stays usable after the interrupt.
  EXPECT_EQ(std::get<std::int64_t>(run_query(db, "SELECT count(*) FROM runs").rows.at(0).at(0)), 6);
  EXPECT_THROW(run_query(db, "SELECT randomblob(1000000000)"), Error);
}

// Functions that load code or hand out raw pointers are refused as input
// errors (QueryError: exit 2), like every other refusal.
TEST(DbQuery, RefusesCodeLoadingAndPointerFunctions) {
  TempDir dir;
  std::string path = make_db(dir);
  for (const char* sql : {"SELECT load_extension('libm')", "SELECT fts3_tokenizer('simple')",
                          "SELECT 1 WHERE load_extension('x') IS NULL"}) {
    EXPECT_THROW(run_query(path, sql), QueryError) << sql;
  }
  // A real write to the schema stays refused although eponymous tables may
  // ask about sqlite_master.
  EXPECT_THROW(run_query(path, "UPDATE sqlite_master SET name = 'x' WHERE 0"), QueryError);
}

TEST(DbQuery, BadSqlIsAnInputError) {
  TempDir dir;
  std::string path = make_db(dir);
  EXPECT_THROW(run_query(path, "SELEC 1"), QueryError);
  EXPECT_THROW(run_query(path, "SELECT * FROM no_such_table"), QueryError);
  EXPECT_THROW(run_query(path, ""), QueryError);
  EXPECT_THROW(run_query(path, "  -- only a comment"), QueryError);
  EXPECT_THROW(run_query(dir.file("missing.db"), "SELECT 1"), NotFound);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));
}

QueryResult tricky() {
  QueryResult r;
  r.columns = {"id", "text", "x", "nothing", "blob"};
  r.rows.push_back({std::int64_t{1}, std::string("plain"), 0.5, std::monostate{}, Blob{"\x01\xff"}});
  r.rows.push_back({std::int64_t{2}, std::string("a,b \"quoted\"\nnext line"), 1e-7,
                    std::monostate{}, Blob{""}});
  return r;
}

TEST(DbQuery, CsvQuotingFollowsRfc4180) {
  EXPECT_EQ(format_csv(tricky()),
            "id,text,x,nothing,blob\r\n"
            "1,plain,0.5,,x'01ff'\r\n"
            "2,\"a,b \"\"quoted\"\"\nnext line\",1e-07,,x''\r\n");
}

TEST(DbQuery, JsonAndTableFormats) {
  EXPECT_EQ(format_json(tricky()),
            "[\n {\"id\": 1, \"text\": \"plain\", \"x\": 0.5, \"nothing\": null, \"blob\": \"x'01ff'\"},\n"
            " {\"id\": 2, \"text\": \"a,b \\\"quoted\\\"\\nnext line\", \"x\": 1e-07, \"nothing\": null, "
            "\"blob\": \"x''\"}\n]\n");
  EXPECT_EQ(format_json(QueryResult{{"a"}, {}}), "[]\n");
  QueryResult small{{"name", "n"}, {{std::string("ab"), std::int64_t{7}}, {std::string("c"), 12.5}}};
  EXPECT_EQ(format_table(small),
            "name     n\n"
            "----  ----\n"
            "ab       7\n"
            "c     12.5\n"
            "(2 rows)\n");
}

TEST(DbQuery, ExportWritesQuotedCsv) {
  TempDir dir;
  std::string path = dir.file("export.db");
  {
    Writer w(path);
    w.register_study(make_study("x", 3));
    w.write_run(make_run(run_id_for("x", 0), 0));
    RunRecord failed = make_run(run_id_for("x", 1), 1);
    failed.status = RunStatus::failed;
    failed.reason = "non_finite, step 12: \"velocity\"\nparticle 3";
    failed.outcomes.clear();
    failed.events.clear();
    w.write_run(std::move(failed));
    w.close();
  }
  std::string before = state_of(path);
  std::string out = dir.file("csv");
  std::vector<std::string> files = export_csv(path, out);
  EXPECT_EQ(state_of(path), before);
  ASSERT_EQ(files.size(), 9u);  // the rest: DbCli.ExportWritesNineFiles, DbExport.*
  std::string runs = read_bytes(out + "/runs.csv");
  std::string results = read_bytes(out + "/run_results.csv");
  std::string outcomes = read_bytes(out + "/outcomes.csv");
  std::string events = read_bytes(out + "/events.csv");
  EXPECT_EQ(runs.rfind("run_id,scene_json,status,reason,", 0), 0u) << runs.substr(0, 80);
  EXPECT_NE(runs.find(",failed,\"non_finite, step 12: \"\"velocity\"\"\nparticle 3\","),
            std::string::npos);
  // Scene JSON has commas and quotes: quoted, quotes doubled.
  EXPECT_NE(runs.find("\"{\"\"fidelity\"\":\"\"fast\"\","), std::string::npos);
  EXPECT_EQ(outcomes.rfind("run_id,prefracture,class,subtype,", 0), 0u);
  EXPECT_EQ(results.rfind("run_id,breakdown_pressure_Pa,max_pressure_Pa,", 0), 0u);
  EXPECT_EQ(events.rfind("run_id,seq,time_s,x_m,y_m,duration_s,", 0), 0u);
  auto lines = [](const std::string& s) {
    std::size_t n = 0;
    for (std::size_t p = s.find("\r\n"); p != std::string::npos; p = s.find("\r\n", p + 2)) ++n;
    return n;
  };
  EXPECT_EQ(lines(runs), 1u + 3u);
  EXPECT_EQ(lines(outcomes), 1u + 1u);
  EXPECT_EQ(lines(events), 1u + 2u);
  EXPECT_THROW(export_csv(dir.file("missing.db"), out), NotFound);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));
}

// The view on rows inserted by hand (not through the writer), so it is
// checked against the documented JSON shape alone.
TEST(DbQuery, InteractionMapViewOnHandInsertedRows) {
  TempDir dir;
  std::string path = dir.file("map.db");
  {
    Connection db = open_for_write(path);
    db.exec(R"sql(
      INSERT INTO study_texts(text_id, text) VALUES (1, '[study]');
      INSERT INTO studies(name, text_id, created_utc, updated_utc) VALUES ('zhou', 1, 't0', 't0');
    )sql");
    auto add_run = [&](const char* id, const std::string& scene, const char* status) {
      Statement s(db, "INSERT INTO runs(run_id, scene_json, status, created_utc) VALUES (?1, ?2, ?3, 't0')");
      s.bind(1, id).bind(2, scene).bind(3, status).run();
    };
    add_run("r30", scene_json(30, 13, 3, 0.5, 2.0, 1, "fast"), "done");
    add_run("r60", scene_json(60, 10, 5, 0.5, 2.0, 1, "fast"), "done");
    add_run("r90", scene_json(90, 8, 5, 0.25, 4.0, 7, "standard"), "pending");
    // Two pre-fractures: one map row per pre-fracture outcome.
    add_run("two",
            R"({"fidelity":"fast","prefractures":[{"theta":0.5235987755982988,"strength_ratio":0.5,)"
            R"("aperture_ratio":2},{"theta":1.5707963267948966,"strength_ratio":0.1,"aperture_ratio":8}],)"
            R"("sigma_H":1.3e7,"sigma_h":3e6,"specimen":{"seed":2}})",
            "done");
    db.exec(R"sql(
      INSERT INTO cells VALUES ('zhou', 0, 'k30', '{"theta_deg":30}'),
                               ('zhou', 1, 'k60', '{"theta_deg":60}'),
                               ('zhou', 2, 'k90', '{"theta_deg":90}'),
                               ('zhou', 3, 'ktwo', '{}');
      INSERT INTO points VALUES ('zhou', 0, 0, '{"theta_deg":30}', 'r30'),
                                ('zhou', 1, 1, '{"theta_deg":60}', 'r60'),
                                ('zhou', 2, 2, '{"theta_deg":90}', 'r90'),
                                ('zhou', 3, 3, '{}', 'two');
      INSERT INTO outcomes(run_id, prefracture, class, subtype, induced_cracks_beyond, reach_beyond_m,
          strands, pressurised_fraction, fluid_volume_m3, band_tensile_cracks, band_shear_cracks,
          slip_m, max_pressure_Pa, injected_volume_m3, cracks_tensile, cracks_shear)
      VALUES ('r30', 0, 'arrest', NULL, 0, 0, 0, 0, 0, 0, 5, 1e-5, 1e7, 1e-6, 10, 5),
             ('r60', 0, 'cross', 'offset', 12, 0.02, 1, 0, 0, 0, 0, 0, 1e7, 1e-6, 30, 2),
             ('two', 0, 'dilate', NULL, 0, 0, 0, 0.8, 1e-7, 4, 0, 0, 1e7, 1e-6, 8, 1),
             ('two', 1, 'not_reached', NULL, 0, 0, 0, 0, 0, 0, 0, 0, 1e7, 1e-6, 8, 1);
    )sql");
  }
  QueryResult r = run_query(path,
                            "SELECT study, theta_deg, sigma_Hmax_MPa, sigma_hmin_MPa, dsigma_MPa, alpha, "
                            "beta, seed, fidelity, class, subtype, run_id, status, prefracture "
                            "FROM interaction_map ORDER BY point, prefracture");
  ASSERT_EQ(r.rows.size(), 5u);
  auto d = [&](std::size_t row, std::size_t col) { return std::get<double>(r.rows[row][col]); };
  auto s = [&](std::size_t row, std::size_t col) {
    const Value& v = r.rows[row][col];
    return std::holds_alternative<std::monostate>(v) ? std::string("NULL") : std::get<std::string>(v);
  };
  auto i = [&](std::size_t row, std::size_t col) { return std::get<std::int64_t>(r.rows[row][col]); };
  // r30: exact degrees and MPa after rounding away the radian round trip.
  EXPECT_EQ(s(0, 0), "zhou");
  EXPECT_EQ(d(0, 1), 30.0);
  EXPECT_EQ(d(0, 2), 13.0);
  EXPECT_EQ(d(0, 3), 3.0);
  EXPECT_EQ(d(0, 4), 10.0);
  EXPECT_EQ(d(0, 5), 0.5);
  EXPECT_EQ(d(0, 6), 2.0);
  EXPECT_EQ(i(0, 7), 1);
  EXPECT_EQ(s(0, 8), "fast");
  EXPECT_EQ(s(0, 9), "arrest");
  EXPECT_EQ(s(0, 10), "NULL");
  EXPECT_EQ(s(0, 11), "r30");
  // r60
  EXPECT_EQ(d(1, 1), 60.0);
  EXPECT_EQ(d(1, 4), 5.0);
  EXPECT_EQ(s(1, 9), "cross");
  EXPECT_EQ(s(1, 10), "offset");
  // r90: pending, no outcome yet, but its cell has coordinates.
  EXPECT_EQ(d(2, 1), 90.0);
  EXPECT_EQ(d(2, 4), 3.0);
  EXPECT_EQ(d(2, 5), 0.25);
  EXPECT_EQ(d(2, 6), 4.0);
  EXPECT_EQ(i(2, 7), 7);
  EXPECT_EQ(s(2, 8), "standard");
  EXPECT_EQ(s(2, 9), "NULL");
  EXPECT_EQ(s(2, 12), "pending");
  // Two pre-fractures: each row takes the angle and ratios of its own.
  EXPECT_EQ(d(3, 1), 30.0);
  EXPECT_EQ(s(3, 9), "dilate");
  EXPECT_EQ(i(3, 13), 0);
  EXPECT_EQ(d(4, 1), 90.0);
  EXPECT_EQ(d(4, 5), 0.1);
  EXPECT_EQ(d(4, 6), 8.0);
  EXPECT_EQ(s(4, 9), "not_reached");
  EXPECT_EQ(i(4, 13), 1);
  EXPECT_EQ(i(4, 7), 2);
  // No column answers to a case-folded stress name by accident.
  EXPECT_THROW(run_query(path, "SELECT sigma_h_MPa FROM interaction_map"), QueryError);
  EXPECT_THROW(run_query(path, "SELECT sigma_H_MPa FROM interaction_map"), QueryError);
  QueryResult cols = run_query(path, "SELECT * FROM interaction_map LIMIT 1");
  for (const char* c : {"study", "theta_deg", "sigma_Hmax_MPa", "sigma_hmin_MPa", "dsigma_MPa",
                        "alpha", "beta", "seed", "fidelity", "class", "subtype", "run_id"}) {
    EXPECT_NE(std::find(cols.columns.begin(), cols.columns.end(), c), cols.columns.end()) << c;
  }
}

}  // namespace
}  // namespace fracmap::db
