// Schema identity and migrations: a new file gets the whole schema; files
// stopped at an older version upgrade; newer or foreign files are refused
// and left byte-for-byte as they were.
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "db/schema.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::file_hash;
using test::TempDir;

std::int64_t objects(Connection& c, const char* type, const char* name) {
  Statement s(c, "SELECT count(*) FROM sqlite_schema WHERE type = ?1 AND name = ?2");
  s.bind(1, type).bind(2, name);
  EXPECT_TRUE(s.step());
  return s.column_int(0);
}

TEST(DbSchema, MigratesFromEmpty) {
  TempDir dir;
  std::string path = dir.file("new.db");
  ASSERT_FALSE(std::filesystem::exists(path));
  Connection db = open_for_write(path);
  EXPECT_EQ(db.query_int("PRAGMA user_version"), schema_version());
  EXPECT_GE(schema_version(), 2);
  EXPECT_EQ(db.query_int("PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(db.query_text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.query_int("PRAGMA foreign_keys"), 1);
  for (const char* t : {"study_texts", "studies", "points", "runs", "outcomes", "cracks", "events",
                        "timeseries", "snapshots"}) {
    EXPECT_EQ(objects(db, "table", t), 1) << t;
  }
  EXPECT_EQ(objects(db, "view", "interaction_map"), 1);
  EXPECT_EQ(objects(db, "view", "study_status"), 1);
  for (const char* v : {"interaction_cells", "point_axes"}) EXPECT_EQ(objects(db, "view", v), 1) << v;
  for (const char* t : {"cells", "point_numbers"}) EXPECT_EQ(objects(db, "table", t), 1) << t;
  EXPECT_EQ(objects(db, "index", "points_run_id"), 1);
  EXPECT_EQ(objects(db, "index", "runs_status"), 1);
  EXPECT_EQ(db.query_text("PRAGMA integrity_check"), "ok");
  // The view compiles against the tables (an empty result, not an error).
  EXPECT_EQ(db.query_int("SELECT count(*) FROM interaction_map"), 0);
}

TEST(DbSchema, UpgradesOneMigrationAtATime) {
  TempDir dir;
  std::string path = dir.file("old.db");
  {
    Connection v1 = open_for_write(path, {1000, 1});
    EXPECT_EQ(v1.query_int("PRAGMA user_version"), 1);
    EXPECT_EQ(objects(v1, "view", "interaction_map"), 0);
    v1.exec("INSERT INTO runs(run_id, scene_json, created_utc) VALUES ('r1', '{}', 'now')");
  }
  Connection latest = open_for_write(path);
  EXPECT_EQ(latest.query_int("PRAGMA user_version"), schema_version());
  EXPECT_EQ(objects(latest, "view", "interaction_map"), 1);
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM runs WHERE run_id = 'r1'"), 1);
  EXPECT_EQ(latest.query_text("PRAGMA integrity_check"), "ok");
}

TEST(DbSchema, Version4KeepsOutcomesAndAcceptsUndecided) {
  TempDir dir;
  std::string path = dir.file("v3.db");
  const char* outcome =
      "INSERT INTO outcomes(run_id, prefracture, class, induced_cracks_beyond, reach_beyond_m, strands, "
      "pressurised_fraction, fluid_volume_m3, band_tensile_cracks, band_shear_cracks, slip_m, "
      "max_pressure_Pa, injected_volume_m3, cracks_tensile, cracks_shear) VALUES "
      "('r1', {}, '{}', 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0)";
  {
    Connection v3 = open_for_write(path, {1000, 3});
    v3.exec("INSERT INTO runs(run_id, scene_json, created_utc) VALUES ('r1', '{}', 'now')");
    v3.exec(fmt::format(fmt::runtime(outcome), 0, "arrest"));
    EXPECT_THROW(v3.exec(fmt::format(fmt::runtime(outcome), 1, "undecided")), Error);
  }
  Connection latest = open_for_write(path);
  EXPECT_EQ(latest.query_int("PRAGMA user_version"), schema_version());
  EXPECT_EQ(latest.query_text("SELECT class FROM outcomes WHERE run_id = 'r1'"), "arrest");
  latest.exec(fmt::format(fmt::runtime(outcome), 1, "undecided"));
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM interaction_map"), 0);  // no points: compiles
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM pragma_table_info('run_results') "
                             "WHERE name IN ('fluid_at_walls_m3', 'cavitation', 'decided_at_s')"),
            3);
  EXPECT_EQ(latest.query_text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM pragma_foreign_key_check"), 0);
}

// Version 7 (docs/decisions/0026): a version-6 file keeps its runs, gains
// the field tables and view, and its old runs have no field rows.
TEST(DbSchema, Version7AddsTheFieldTablesToOldFiles) {
  TempDir dir;
  std::string path = dir.file("v6.db");
  {
    Connection v6 = open_for_write(path, {1000, 6});
    EXPECT_EQ(objects(v6, "table", "field_results"), 0);
    v6.exec("INSERT INTO runs(run_id, scene_json, status, created_utc) VALUES ('r1', '{}', 'done', 'now')");
  }
  Connection latest = open_for_write(path);
  EXPECT_EQ(latest.query_int("PRAGMA user_version"), schema_version());
  EXPECT_GE(schema_version(), 7);
  for (const char* t : {"field_results", "field_magnitudes"}) EXPECT_EQ(objects(latest, "table", t), 1) << t;
  EXPECT_EQ(objects(latest, "view", "field_runs"), 1);
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM runs WHERE status = 'done'"), 1);
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM field_runs"), 0);  // compiles; no figures for old runs
  // A class outside the outcomes' classes is refused.
  EXPECT_THROW(latest.exec("INSERT INTO field_results VALUES ('r1', 'crossed', 0, 0, 0, 0, 0, 0, NULL, NULL, "
                           "NULL, 0, NULL, NULL, NULL, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0)"),
               Error);
  EXPECT_EQ(latest.query_text("PRAGMA integrity_check"), "ok");
}

// Version 8 (docs/decisions/0033): a version-7 file keeps its studies, whose
// scene file is unknown (NULL) until they are registered again.
TEST(DbSchema, Version8AddsTheStudysSceneFileToOldFiles) {
  TempDir dir;
  std::string path = dir.file("v7.db");
  {
    Connection v7 = open_for_write(path, {1000, 7});
    v7.exec("INSERT INTO study_texts(text) VALUES ('[study]')");
    v7.exec("INSERT INTO studies(name, text_id, created_utc, updated_utc) VALUES ('s', 1, 'now', 'now')");
    EXPECT_EQ(v7.query_int("SELECT count(*) FROM pragma_table_info('studies') WHERE name = 'scene_text_id'"), 0);
  }
  Connection latest = open_for_write(path);
  EXPECT_EQ(latest.query_int("PRAGMA user_version"), schema_version());
  EXPECT_GE(schema_version(), 8);
  EXPECT_EQ(latest.query_int("SELECT count(*) FROM studies WHERE name = 's' AND scene_text_id IS NULL"), 1);
  latest.exec("INSERT INTO study_texts(text) VALUES ('preset = \"bonner-field\"')");
  latest.exec("UPDATE studies SET scene_text_id = 2 WHERE name = 's'");
  EXPECT_EQ(latest.query_text("SELECT t.text FROM studies s JOIN study_texts t ON t.text_id = s.scene_text_id"),
            "preset = \"bonner-field\"");
  // It refers to a stored text.
  EXPECT_THROW(latest.exec("UPDATE studies SET scene_text_id = 99 WHERE name = 's'"), Error);
  EXPECT_EQ(latest.query_text("PRAGMA integrity_check"), "ok");
}

TEST(DbSchema, ReopeningChangesNothing) {
  TempDir dir;
  std::string path = dir.file("again.db");
  { Connection a = open_for_write(path); }
  std::string before = file_hash(path);
  { Connection b = open_for_write(path); }
  EXPECT_EQ(file_hash(path), before);
  Connection r = open_read_only(path);
  EXPECT_EQ(r.query_int("PRAGMA user_version"), schema_version());
}

// A file whose user_version says older than its tables (issue 19: "view
// interaction_map already exists" from `run`) is refused naming the version.
TEST(DbSchema, OlderVersionThanItsTablesIsNamed) {
  TempDir dir;
  std::string path = dir.file("relabelled.db");
  {
    Connection db = open_for_write(path);
    db.exec("PRAGMA user_version = 1");
  }
  try {
    Connection db = open_for_write(path);
    FAIL() << "a file relabelled as version 1 was migrated";
  } catch (const SchemaError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("says schema version 1"), std::string::npos) << m;
    EXPECT_NE(m.find("upgrading it to version 2 failed"), std::string::npos) << m;
    EXPECT_NE(m.find("interaction_map"), std::string::npos) << m;
  }
  Connection r = open_read_only(path);  // nothing half-done: the migration rolled back
  EXPECT_EQ(r.query_int("PRAGMA user_version"), 1);
}

TEST(DbSchema, RefusesNewerSchema) {
  TempDir dir;
  std::string path = dir.file("future.db");
  {
    Connection db = open_for_write(path);
    db.exec(fmt::format("PRAGMA user_version = {}", schema_version() + 1));
    db.exec("PRAGMA journal_mode = DELETE");  // a single file to hash
  }
  std::string before = file_hash(path);
  try {
    Connection db = open_for_write(path);
    FAIL() << "a newer database was opened for writing";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_read_only(path), SchemaError);
  EXPECT_EQ(file_hash(path), before);
}

TEST(DbSchema, RefusesForeignApplicationId) {
  TempDir dir;
  std::string path = dir.file("foreign.db");
  {
    Connection db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    db.exec("PRAGMA application_id = 305419896; CREATE TABLE t(a); INSERT INTO t VALUES (1);");
  }
  std::string before = file_hash(path);
  try {
    Connection db = open_for_write(path);
    FAIL() << "a foreign database was opened";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("not a fracmap database"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_read_only(path), SchemaError);
  EXPECT_EQ(file_hash(path), before);
}

TEST(DbSchema, RefusesPlainSqliteAndNonSqliteFiles) {
  TempDir dir;
  std::string plain = dir.file("plain.db");
  {
    Connection db(plain, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    db.exec("CREATE TABLE t(a)");  // application_id 0 but not empty: not ours
  }
  std::string plain_before = file_hash(plain);
  EXPECT_THROW(open_for_write(plain), SchemaError);
  EXPECT_EQ(file_hash(plain), plain_before);

  std::string text = dir.file("notes.txt");
  { std::ofstream(text) << "this is not a database, but it is long enough to have a header\n"; }
  std::string text_before = file_hash(text);
  EXPECT_THROW(open_for_write(text), SchemaError);
  EXPECT_THROW(open_read_only(text), SchemaError);
  EXPECT_EQ(file_hash(text), text_before);
}

TEST(DbSchema, ReadOnlyOpenNeverCreates) {
  TempDir dir;
  std::string path = dir.file("missing.db");
  EXPECT_THROW(open_read_only(path), NotFound);
  EXPECT_FALSE(std::filesystem::exists(path));
  // An empty file is not a fracmap database either (and stays empty).
  { std::ofstream touch(path); }
  EXPECT_THROW(open_read_only(path), SchemaError);
  EXPECT_EQ(std::filesystem::file_size(path), 0u);
}

TEST(DbSchema, MigrationsAreOrderedAndNonEmpty) {
  ASSERT_EQ(static_cast<int>(migrations().size()), schema_version());
  for (const std::string& m : migrations()) EXPECT_FALSE(m.empty());
  // The view is built from the JSON path constants.
  EXPECT_NE(migrations()[1].find("$.sigma_H"), std::string::npos);
  EXPECT_NE(migrations()[1].find("$.prefractures["), std::string::npos);
}

}  // namespace
}  // namespace fracmap::db
