// The database subcommands of the `fracmap` binary: exit codes, one-line
// errors, refusals that leave the file alone, and status/query while a
// writer is committing.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::file_hash;
using test::make_run;
using test::make_study;
using test::read_bytes;
using test::run_id_for;
using test::TempDir;

struct Result {
  int rc;
  std::string out, err;
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `RUNNER fracmap ARGS` in dir (RUNNER: a command that runs fracmap,
// e.g. as another user, or empty); stdout and stderr captured.
Result fracmap_as(const TempDir& dir, const std::string& runner, const std::string& args,
                  const std::string& tag = "cmd") {
  std::string out = dir.file(tag + ".out"), err = dir.file(tag + ".err");
  std::string cmd = fmt::format("cd {} && {}{} {} >{} 2>{}", quote(dir.file("")), runner, FRACMAP_EXE, args,
                                quote(out), quote(err));
  int status = std::system(cmd.c_str());
  int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return {rc, read_bytes(out), read_bytes(err)};
}

Result fracmap(const TempDir& dir, const std::string& args, const std::string& tag = "cmd") {
  return fracmap_as(dir, "", args, tag);
}

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

std::string make_db(const TempDir& dir, const char* name = "fracmap.db") {
  std::string path = dir.file(name);
  Writer w(path);
  w.register_study(make_study("cli", 4));
  w.write_run(make_run(run_id_for("cli", 0), 0));
  w.write_run(make_run(run_id_for("cli", 1), 1));
  w.close();
  return path;
}

TEST(DbCli, MissingDatabaseIsAnInputErrorAndIsNotCreated) {
  TempDir dir;
  for (const char* args : {"status", "query \"SELECT 1\"", "export --csv out",
                           "status --db other.db", "query --db other.db \"SELECT 1\""}) {
    Result r = fracmap(dir, args);
    EXPECT_EQ(r.rc, 2) << args;
    EXPECT_EQ(lines(r.err), 1u) << args << ": " << r.err;
    EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("fracmap.db"))) << args;
    EXPECT_FALSE(std::filesystem::exists(dir.file("other.db"))) << args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST(DbCli, QueryFormats) {
  TempDir dir;
  make_db(dir);  // the default path, fracmap.db in the working directory
  std::string sql = quote("SELECT status, count(*) AS n FROM runs GROUP BY status ORDER BY status");
  Result table = fracmap(dir, "query " + sql);
  EXPECT_EQ(table.rc, 0) << table.err;
  EXPECT_EQ(table.out, "status   n\n-------  -\ndone     2\npending  2\n(2 rows)\n");
  Result csv = fracmap(dir, "query --format csv " + sql);
  EXPECT_EQ(csv.rc, 0) << csv.err;
  EXPECT_EQ(csv.out, "status,n\r\ndone,2\r\npending,2\r\n");
  Result json = fracmap(dir, "query --db fracmap.db --format json " + sql);
  EXPECT_EQ(json.rc, 0) << json.err;
  EXPECT_EQ(json.out, "[\n {\"status\": \"done\", \"n\": 2},\n {\"status\": \"pending\", \"n\": 2}\n]\n");
  Result bad = fracmap(dir, "query --format xml " + sql);
  EXPECT_EQ(bad.rc, 2);
  Result syntax = fracmap(dir, "query " + quote("SELEC 1"));
  EXPECT_EQ(syntax.rc, 2);
  EXPECT_EQ(lines(syntax.err), 1u) << syntax.err;
}

// The issue-19 bounds: an endless CTE stops at --max-rows with a note on
// stderr (the rows before it written), an endless count(*) at --timeout
// (exit 1), a gigabyte blob at SQLite's length limit; SQL from -f and stdin.
TEST(DbCli, QueryIsBoundedAndReadsSqlFromAFileOrStdin) {
  TempDir dir;
  make_db(dir);
  const std::string endless = "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) ";
  Result rows = fracmap(dir, "query --format csv --max-rows 3 " + quote(endless + "SELECT i FROM n"));
  EXPECT_EQ(rows.rc, 0) << rows.err;
  EXPECT_EQ(rows.out, "i\r\n1\r\n2\r\n3\r\n");
  EXPECT_NE(rows.err.find("stopped at 3 rows (--max-rows)"), std::string::npos) << rows.err;
  const auto t0 = std::chrono::steady_clock::now();
  Result slow = fracmap(dir, "query --timeout 0.5 " + quote(endless + "SELECT count(*) FROM n"));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(slow.rc, 1);
  EXPECT_NE(slow.err.find("--timeout"), std::string::npos) << slow.err;
  EXPECT_LT(wall, 30.0);  // interrupted, not run to the end (which never comes)
  for (const char* big : {"SELECT length(randomblob(1000000000))", "SELECT zeroblob(1000000000)"}) {
    Result b = fracmap(dir, std::string("query ") + quote(big));
    EXPECT_EQ(b.rc, 1) << big;
    EXPECT_NE(b.err.find("too big"), std::string::npos) << b.err;
  }
  {
    std::ofstream(dir.file("q.sql")) << "-- counts\nSELECT count(*) AS n FROM runs;\n";
  }
  Result file = fracmap(dir, "query --format csv -f q.sql");
  EXPECT_EQ(file.rc, 0) << file.err;
  EXPECT_EQ(file.out, "n\r\n4\r\n");
  Result in = fracmap(dir, "query --format csv - < q.sql");
  EXPECT_EQ(in.rc, 0) << in.err;
  EXPECT_EQ(in.out, "n\r\n4\r\n");
  Result missing = fracmap(dir, "query -f nothing.sql");
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("nothing.sql"), std::string::npos) << missing.err;
  Result none = fracmap(dir, "query");
  EXPECT_EQ(none.rc, 2);
  Result both = fracmap(dir, "query -f q.sql " + quote("SELECT 1"));
  EXPECT_EQ(both.rc, 2);
}

// A database in a folder the reader cannot write (WAL mode keeps its -shm
// beside the file): query and status open it immutable and say so on stderr;
// with a pending write-ahead log they fail with a message, never with
// "attempt to write a readonly database". Root ignores folder permissions,
// so as root fracmap runs as nobody (setpriv, util-linux).
TEST(DbCli, ReadsADatabaseInAReadOnlyFolder) {
  TempDir dir;
  std::filesystem::create_directory(dir.file("ro"));
  make_db(dir, "ro/fracmap.db");
  namespace fs = std::filesystem;
  const auto open_perms = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec;
  fs::permissions(dir.file(""), open_perms);
  const std::string as_reader = ::geteuid() == 0 ? "setpriv --reuid=nobody --regid=nogroup --clear-groups " : "";
  auto read_only = [&](bool on) {
    fs::permissions(dir.file("ro"), on ? open_perms & ~fs::perms::owner_write : open_perms);
  };
  read_only(true);
  auto run = [&](const std::string& args) { return fracmap_as(dir, as_reader, args); };
  Result q = run("query --format csv --db ro/fracmap.db " + quote("SELECT count(*) AS n FROM runs"));
  EXPECT_EQ(q.rc, 0) << q.err;
  EXPECT_EQ(q.out, "n\r\n4\r\n");
  EXPECT_NE(q.err.find("read-only"), std::string::npos) << q.err;
  Result st = run("status --db ro/fracmap.db");
  EXPECT_EQ(st.rc, 0) << st.err;
  EXPECT_NE(st.out.find("runs: 4"), std::string::npos) << st.out;
  read_only(false);
  { std::ofstream(dir.file("ro/fracmap.db-wal")) << "not empty"; }
  read_only(true);
  Result wal = run("query --db ro/fracmap.db " + quote("SELECT 1"));
  EXPECT_EQ(wal.rc, 1);
  EXPECT_NE(wal.err.find("write-ahead log"), std::string::npos) << wal.err;
  EXPECT_EQ(lines(wal.err), 1u) << wal.err;
  read_only(false);
}

TEST(DbCli, QueryRefusesWritesWithExit2AndTheFileUnchanged) {
  TempDir dir;
  std::string path = make_db(dir);
  std::string before = file_hash(path) + file_hash(path + "-wal");
  for (const char* sql : {"INSERT INTO study_texts(text) VALUES ('x')", "UPDATE runs SET host = 'h'",
                          "DELETE FROM runs", "DROP TABLE cracks", "ATTACH 'x.db' AS x",
                          "PRAGMA user_version = 5", "PRAGMA journal_mode = DELETE", "VACUUM",
                          "CREATE TABLE t(a)", "ALTER TABLE runs ADD COLUMN z", "DETACH main",
                          "REPLACE INTO study_texts(text) VALUES ('x')",
                          "SELECT 1; DELETE FROM runs"}) {
    Result r = fracmap(dir, "query " + quote(sql));
    EXPECT_EQ(r.rc, 2) << sql;
    EXPECT_EQ(lines(r.err), 1u) << sql << ": " << r.err;
    EXPECT_NE(r.err.find("refused"), std::string::npos) << sql << ": " << r.err;
    EXPECT_EQ(r.out, "") << sql;
    EXPECT_EQ(file_hash(path) + file_hash(path + "-wal"), before) << sql;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.db")));
  Result ok = fracmap(dir, "query " + quote("PRAGMA integrity_check"));
  EXPECT_EQ(ok.rc, 0);
  EXPECT_NE(ok.out.find("ok"), std::string::npos);
}

TEST(DbCli, ForeignOrNewerDatabaseIsAnInputError) {
  TempDir dir;
  std::string path = make_db(dir, "future.db");
  {
    Connection c(path, SQLITE_OPEN_READWRITE);
    c.exec("PRAGMA user_version = 99");
  }
  Result r = fracmap(dir, "status --db future.db");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("newer"), std::string::npos) << r.err;
  {
    Connection c(dir.file("foreign.db"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    c.exec("PRAGMA application_id = 42; CREATE TABLE t(a)");
  }
  Result f = fracmap(dir, "query --db foreign.db \"SELECT 1\"");
  EXPECT_EQ(f.rc, 2);
  EXPECT_NE(f.err.find("not a fracmap database"), std::string::npos) << f.err;
}

TEST(DbCli, StatusAndQueryWorkWhileTheWriterCommits) {
  TempDir dir;
  std::string path = dir.file("fracmap.db");
  constexpr std::int64_t kRuns = 120;
  Writer w(path, {4, 10000});
  w.register_study(make_study("live", kRuns)).get();
  for (std::int64_t i = 0; i < kRuns / 2; ++i) w.write_run(make_run(run_id_for("live", i), i));
  w.flush();  // half done; the write connection stays open, WAL not checkpointed away

  std::atomic<bool> done_writing{false}, first_pass{false};
  std::thread producer([&] {
    // The first status/query pass sees the study half done; the later ones
    // race the commits below.
    while (!first_pass) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (std::int64_t i = kRuns / 2; i < kRuns; ++i) {
      w.mark_running(run_id_for("live", i), "live", 1);
      RunRecord rec = make_run(run_id_for("live", i), i);
      for (int k = 0; k < 300; ++k) rec.cracks.push_back(rec.cracks.front());
      w.write_run(std::move(rec));
    }
    w.flush();
    done_writing = true;
  });
  int passes = 0, mid = 0;
  do {
    Result s = fracmap(dir, "status", "status");
    EXPECT_EQ(s.rc, 0) << s.err;
    EXPECT_NE(s.out.find("live"), std::string::npos) << s.out;
    Result q = fracmap(dir, "query --format csv " +
                                quote("SELECT count(*) FROM runs WHERE status = 'done'"),
                       "query");
    EXPECT_EQ(q.rc, 0) << q.err;
    std::int64_t n = std::stoll(q.out.substr(q.out.find('\n') + 1));
    EXPECT_GE(n, kRuns / 2);
    if (n < kRuns) ++mid;
    ++passes;
    first_pass = true;
  } while (!done_writing);
  producer.join();
  w.close();
  EXPECT_GT(passes, 0);
  EXPECT_GT(mid, 0);  // at least the first pass saw the study unfinished
  Result s = fracmap(dir, "status");
  EXPECT_EQ(s.rc, 0);
  EXPECT_NE(s.out.find(fmt::format("runs: {}  done {}", kRuns, kRuns)), std::string::npos) << s.out;
  Result ic = fracmap(dir, "query " + quote("PRAGMA integrity_check"));
  EXPECT_NE(ic.out.find("ok"), std::string::npos);
}

TEST(DbCli, ExportWritesNineFiles) {
  TempDir dir;
  make_db(dir);
  Result r = fracmap(dir, "export --csv out");
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(lines(r.out), 9u) << r.out;  // no field results: no field_*.csv
  for (const char* f : {"runs.csv", "run_results.csv", "outcomes.csv", "points.csv", "map.csv",
                        "cells.csv", "timeseries.csv", "cracks.csv", "events.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(std::string("out/") + f))) << f;
  }
  // The map carries every axis as a column.
  std::string map = read_bytes(dir.file("out/map.csv"));
  const std::string header = map.substr(0, map.find('\n'));
  EXPECT_NE(header.find("axis theta_deg"), std::string::npos) << header;
  EXPECT_NE(header.find("axis seed"), std::string::npos) << header;
  EXPECT_NE(header.find("cell"), std::string::npos) << header;
  std::string cells = read_bytes(dir.file("out/cells.csv"));
  EXPECT_NE(cells.find("p_cross"), std::string::npos);
  std::string events = read_bytes(dir.file("out/events.csv"));
  EXPECT_EQ(std::count(events.begin(), events.end(), '\n'), 1 + 2 * 2);  // header + 2 runs x 2
  Result missing_arg = fracmap(dir, "export");
  EXPECT_EQ(missing_arg.rc, 2);
  // --study: the study's files; an unknown one is an input error naming the studies there.
  Result study = fracmap(dir, "export --csv only --study cli");
  EXPECT_EQ(study.rc, 0) << study.err;
  EXPECT_EQ(std::count(study.out.begin(), study.out.end(), '\n'), 9);
  Result unknown = fracmap(dir, "export --csv none --study zhou");
  EXPECT_EQ(unknown.rc, 2);
  EXPECT_NE(unknown.err.find("study 'zhou' is not in 'fracmap.db'; its studies: cli"), std::string::npos)
      << unknown.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("none")));
  EXPECT_EQ(fracmap(dir, "export --study cli").rc, 2);  // --study needs --csv
}

}  // namespace
}  // namespace fracmap::db
