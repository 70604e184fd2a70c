// `fracmap status` and `status --json` on a hand-built database of a real
// study text: the latest invocation's elapsed time, the ETA from the study's
// measured runs, the points running now, and whether a runner holds the file.
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <thread>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "db/schema.h"
#include "db/writer.h"
#include "studies/estimate.h"
#include "studies/run_record.h"
#include "studies/runner_lock.h"
#include "studies/study.h"
#include "tests/db/db_fixtures.h"

namespace fracmap {
namespace {

using db::test::read_bytes;
using db::test::TempDir;

struct Result {
  int rc;
  std::string out, err;
};

Result fracmap(const TempDir& dir, const std::string& args) {
  const std::string out = dir.file("cmd.out"), err = dir.file("cmd.err");
  const std::string cmd =
      fmt::format("cd '{}' && {} {} >'{}' 2>'{}'", dir.file(""), FRACMAP_EXE, args, out, err);
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_bytes(out), read_bytes(err)};
}

// The first number after "key": in a JSON text; NaN when absent or null.
double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\":(-?[0-9.eE+-]+)"))) return std::nan("");
  return std::stod(m[1]);
}

constexpr const char* kStudy = R"([study]
name = "mon"
scene = "zhou2008-lab"
fidelity = "fast"
seeds = [1]
[axes]
theta_deg = [30, 45, 60, 90]
)";

TEST(StatusCli, ElapsedEtaAndTheRunningPoint) {
  TempDir dir;
  const std::string path = dir.file("fracmap.db");
  const study::Study s = study::load_study_text(kStudy, "mon.toml", dir.file(""));
  ASSERT_EQ(s.points.size(), 4u);
  const auto begin = std::chrono::steady_clock::now();
  {
    db::Writer w(path);
    w.register_study(study::study_record(s)).get();
    // Point 3 failed in an earlier invocation: this one (registered again
    // after it) runs it again, so it is left.
    w.mark_running(s.points[3].run_id, "mon", 1).get();
    w.mark_failed(s.points[3].run_id, "earlier").get();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // utc stamps have ms
    w.register_study(study::study_record(s)).get();
    // Points 0 and 1 done in 2 s and 4 s at one thread: the study's rate.
    for (int i = 0; i < 2; ++i) {
      db::RunRecord r;
      r.run_id = s.points[static_cast<std::size_t>(i)].run_id;
      r.status = db::RunStatus::done;
      r.timings = {2.0 * (i + 1), 3.0, 1000, 700};
      r.provenance.threads = 1;
      w.mark_running(r.run_id, "mon", 1).get();
      w.write_run(std::move(r)).get();
    }
    w.mark_running(s.points[2].run_id, "mon", 1).get();
    w.close();
  }
  // The four points share one estimate (theta does not enter it): each run
  // left (2 running, 3 failed before) costs the mean of the two measured,
  // 3 s; the running one less what it has run.
  for (std::size_t i = 1; i < 4; ++i) {
    ASSERT_EQ(study::estimated_particle_steps(s.points[i].scene),
              study::estimated_particle_steps(s.points[0].scene));
  }
  Result j = fracmap(dir, "status --json");
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  ASSERT_EQ(j.rc, 0) << j.err;
  EXPECT_NE(j.out.find("\"runs\":{\"total\":4,\"done\":2,\"running\":1,\"pending\":0,\"failed\":1,"),
            std::string::npos)
      << j.out;
  EXPECT_NE(j.out.find("\"runner_active\":false"), std::string::npos) << j.out;
  const double eta = json_number(j.out, "eta_s");
  EXPECT_LE(eta, 6.0) << j.out;
  EXPECT_GE(eta, 6.0 - waited - 1.0) << j.out;  // started_utc has ms; the clock ran meanwhile
  const double elapsed = json_number(j.out, "elapsed_s");
  EXPECT_GE(elapsed, 0.0) << j.out;
  EXPECT_LE(elapsed, waited + 1.0) << j.out;
  EXPECT_NE(j.out.find(fmt::format("\"running\":[{{\"point\":2,\"cell\":2,\"seed\":1,\"run_id\":\"{}\"",
                                   s.points[2].run_id)),
            std::string::npos)
      << j.out;
  EXPECT_NE(j.out.find("rate from 2 of the study's done run(s)"), std::string::npos) << j.out;

  // The table: the counts, elapsed and ETA columns, the running point, and
  // that no runner holds the file (the running row was left behind).
  Result t = fracmap(dir, "status");
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("runs: 4  done 2  running 1  pending 0  failed 1"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("elapsed       ETA"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find(fmt::format("running: point 2 (cell 2, seed 1) run {}", s.points[2].run_id)),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("no `fracmap run` holds the database"), std::string::npos) << t.out;

  // Point 3 fails again in this invocation: no longer left, the ETA is the
  // running run's alone.
  {
    db::Writer w(path);
    w.mark_running(s.points[3].run_id, "mon", 1).get();
    w.mark_failed(s.points[3].run_id, "again").get();
    w.close();
  }
  Result k = fracmap(dir, "status --json");
  const double waited_k = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const double eta_k = json_number(k.out, "eta_s");
  EXPECT_LE(eta_k, 3.0) << k.out;
  EXPECT_GE(eta_k, 3.0 - waited_k - 1.0) << k.out;
  EXPECT_NE(k.out.find("1 run(s) left, 1 running now"), std::string::npos) << k.out;

  // With the runner's lock held (as `fracmap run` holds it), status says so.
  {
    study::RunnerLock lock(path);
    Result held = fracmap(dir, "status --json");
    EXPECT_NE(held.out.find("\"runner_active\":true"), std::string::npos) << held.out;
    Result table = fracmap(dir, "status");
    EXPECT_EQ(table.out.find("no `fracmap run` holds"), std::string::npos) << table.out;
  }
}

TEST(StatusCli, NothingRunningHasNoEta) {
  TempDir dir;
  const study::Study s = study::load_study_text(kStudy, "mon.toml", dir.file(""));
  {
    db::Writer w(dir.file("fracmap.db"));
    w.register_study(study::study_record(s)).get();
    db::RunRecord r;
    r.run_id = s.points[0].run_id;
    r.timings = {1.0, 3.0, 1000, 700};
    w.mark_running(r.run_id, "mon", 1).get();
    w.write_run(std::move(r)).get();
    w.close();
  }
  Result j = fracmap(dir, "status --json");
  ASSERT_EQ(j.rc, 0) << j.err;
  EXPECT_NE(j.out.find("\"eta_s\":null"), std::string::npos) << j.out;
  EXPECT_NE(j.out.find("\"running\":[]"), std::string::npos) << j.out;
  // Elapsed: from the registration to the last run's end.
  EXPECT_GE(json_number(j.out, "elapsed_s"), 0.0) << j.out;
}

// A file of schema 5 (before points had cells), read and never upgraded by
// status: its counts, and a line saying what needs version 6.
TEST(StatusCli, OlderSchemaGivesTheCountsAlone) {
  TempDir dir;
  db::open_for_write(dir.file("fracmap.db"), {10000, 5});
  Result t = fracmap(dir, "status");
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("runs: 0  done 0"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("schema version 5: elapsed, ETA and the running points need version 6"),
            std::string::npos)
      << t.out;
  EXPECT_EQ(db::test::count(dir.file("fracmap.db"), "PRAGMA user_version"), 5);
  Result j = fracmap(dir, "status --json");
  ASSERT_EQ(j.rc, 0) << j.err;
  EXPECT_NE(j.out.find("\"studies\":[]"), std::string::npos) << j.out;
}

}  // namespace
}  // namespace fracmap
