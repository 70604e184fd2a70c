// The single writer: runs from many producer threads land whole; a failing
// run leaves no rows; errors reach the caller; readers work mid-stream.
#include <sqlite3.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "db/json_text.h"
#include "db/query.h"
#include "db/reader.h"
#include "db/schema.h"
#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::db {
namespace {

using test::count;
using test::cracks_for;
using test::make_run;
using test::make_study;
using test::run_id_for;
using test::TempDir;

// Rows of one run across the per-run tables.
struct RunRows {
  std::int64_t outcomes, cracks, events, timeseries, snapshots;
};

RunRows rows_of(Connection& c, const std::string& run_id) {
  auto n = [&](const char* table) {
    Statement s(c, fmt::format("SELECT count(*) FROM {} WHERE run_id = ?1", table));
    s.bind(1, run_id);
    EXPECT_TRUE(s.step());
    return s.column_int(0);
  };
  return {n("outcomes"), n("cracks"), n("events"), n("timeseries"), n("snapshots")};
}

void expect_whole(Connection& c, const std::string& run_id, std::int64_t i) {
  RunRows r = rows_of(c, run_id);
  EXPECT_EQ(r.outcomes, 1) << run_id;
  EXPECT_EQ(r.cracks, cracks_for(i)) << run_id;
  EXPECT_EQ(r.events, 2) << run_id;
  EXPECT_EQ(r.timeseries, 5) << run_id;
  EXPECT_EQ(r.snapshots, 2) << run_id;
}

void expect_no_rows(Connection& c, const std::string& run_id) {
  RunRows r = rows_of(c, run_id);
  EXPECT_EQ(r.outcomes + r.cracks + r.events + r.timeseries + r.snapshots, 0) << run_id;
}

std::string status_of(Connection& c, const std::string& run_id) {
  Statement s(c, "SELECT status FROM runs WHERE run_id = ?1");
  s.bind(1, run_id);
  return s.step() ? s.column_text(0) : "";
}

TEST(DbWriter, ManyRunsFromSeveralProducersLandWhole) {
  TempDir dir;
  std::string path = dir.file("many.db");
  constexpr int kProducers = 4;
  constexpr std::int64_t kPerProducer = 40;
  constexpr std::int64_t kRuns = kProducers * kPerProducer;
  {
    Writer w(path, {/*queue_capacity=*/3, 10000});  // small: producers block on a full queue
    w.register_study(make_study("many", kRuns)).get();
    std::vector<std::thread> producers;
    for (int p = 0; p < kProducers; ++p) {
      producers.emplace_back([&w, p] {
        for (std::int64_t k = 0; k < kPerProducer; ++k) {
          std::int64_t i = p * kPerProducer + k;
          w.mark_running(run_id_for("many", i), "many", 2);
          w.write_run(make_run(run_id_for("many", i), i));
        }
      });
    }
    for (auto& t : producers) t.join();
    w.close();  // drains; throws if anything failed
    EXPECT_TRUE(w.failures().empty());
  }
  Reader reader(path);
  StatusReport s = reader.status();
  EXPECT_EQ(s.runs[static_cast<std::size_t>(RunStatus::done)], kRuns);
  ASSERT_EQ(s.studies.size(), 1u);
  EXPECT_EQ(s.studies[0].points, kRuns);
  EXPECT_EQ(s.studies[0].counts[static_cast<std::size_t>(RunStatus::done)], kRuns);
  for (std::int64_t i = 0; i < kRuns; ++i) expect_whole(reader.connection(), run_id_for("many", i), i);
  Connection& c = reader.connection();
  EXPECT_EQ(c.query_int("SELECT count(*) FROM runs WHERE attempts = 1 AND threads = 2 "
                        "AND started_utc IS NOT NULL AND finished_utc IS NOT NULL "
                        "AND study = 'many' AND study_text_id IS NOT NULL"),
            kRuns);
  EXPECT_EQ(c.query_text("SELECT json_extract(libraries_json, '$.SQLite') FROM runs LIMIT 1"),
            "3.40.1");
  EXPECT_EQ(c.query_text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(c.query_int("SELECT count(*) FROM pragma_foreign_key_check"), 0);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM snapshots WHERE encoding = 'binary' "
                        "AND typeof(payload) = 'blob' AND length(payload) = 3"),
            kRuns);
}

// Registers one study of two runs and marks both running.
void prepare_two(Writer& w) {
  w.register_study(make_study("aon", 2)).get();
  w.mark_running(run_id_for("aon", 0), "aon", 1).get();
  w.mark_running(run_id_for("aon", 1), "aon", 1).get();
}

TEST(DbWriter, RunIsAllOrNothingOnConstraintViolation) {
  TempDir dir;
  std::string path = dir.file("aon.db");
  Writer w(path);
  prepare_two(w);
  RunRecord bad = make_run(run_id_for("aon", 0), 0);
  // Same pre-fracture twice: the outcomes primary key fails after the run
  // row was updated; everything of the run must roll back.
  bad.outcomes.push_back(bad.outcomes.front());
  WriteResult f = w.write_run(std::move(bad));
  EXPECT_THROW(f.get(), Error);
  w.write_run(make_run(run_id_for("aon", 1), 1)).get();
  ASSERT_EQ(w.failures().size(), 1u);
  EXPECT_NE(w.failures()[0].find(run_id_for("aon", 0)), std::string::npos) << w.failures()[0];
  EXPECT_THROW(w.close(), Error);

  Reader r(path);
  Connection& c = r.connection();
  expect_no_rows(c, run_id_for("aon", 0));
  EXPECT_EQ(status_of(c, run_id_for("aon", 0)), "running");
  EXPECT_EQ(c.query_int(fmt::format("SELECT count(*) FROM runs WHERE run_id = '{}' AND wall_s IS NULL",
                                    run_id_for("aon", 0))),
            1);
  expect_whole(c, run_id_for("aon", 1), 1);
  EXPECT_EQ(status_of(c, run_id_for("aon", 1)), "done");
  EXPECT_EQ(c.query_text("PRAGMA integrity_check"), "ok");
}

TEST(DbWriter, RunIsAllOrNothingOnLateFailures) {
  TempDir dir;
  std::string path = dir.file("late.db");
  Writer w(path);
  prepare_two(w);
  // A non-finite value in the very last row, after thousands of others.
  RunRecord nan_run = make_run(run_id_for("aon", 0), 6);
  nan_run.snapshots.back().time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.write_run(std::move(nan_run)).get(), Error);
  // Invalid JSON in the metrics column: a CHECK constraint.
  RunRecord bad_json = make_run(run_id_for("aon", 1), 1);
  bad_json.outcomes[0].metrics_json = "{not json";
  EXPECT_THROW(w.write_run(std::move(bad_json)).get(), Error);
  EXPECT_EQ(w.failures().size(), 2u);
  EXPECT_THROW(w.close(), Error);

  Connection c = open_read_only(path);
  expect_no_rows(c, run_id_for("aon", 0));
  expect_no_rows(c, run_id_for("aon", 1));
  EXPECT_EQ(c.query_int("SELECT count(*) FROM runs WHERE status = 'running'"), 2);
  EXPECT_EQ(c.query_text("PRAGMA integrity_check"), "ok");
}

TEST(DbWriter, ErrorsReachTheCaller) {
  TempDir dir;
  std::string path = dir.file("errors.db");
  Writer w(path);
  w.register_study(make_study("e", 1)).get();
  try {
    w.write_run(make_run("no-such-run", 0)).get();
    FAIL() << "an unregistered run was written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not registered"), std::string::npos) << e.what();
  }
  RunRecord pending = make_run(run_id_for("e", 0), 0);
  pending.status = RunStatus::pending;
  EXPECT_THROW(w.write_run(std::move(pending)).get(), Error);
  // A failure the caller never waited for is still reported by close().
  (void)w.mark_running("ghost", "e", 1);
  w.flush();
  EXPECT_EQ(w.failures().size(), 3u);
  try {
    w.close();
    FAIL() << "close() hid failed writes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 database write(s) failed"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(w.write_run(make_run(run_id_for("e", 0), 0)), Error);  // closed
}

TEST(DbWriter, StatusTransitions) {
  TempDir dir;
  std::string path = dir.file("status.db");
  Writer w(path);
  w.register_study(make_study("s", 3)).get();
  std::string a = run_id_for("s", 0), b = run_id_for("s", 1), c = run_id_for("s", 2);
  w.mark_running(a, "s", 4).get();
  w.mark_interrupted(a, "Ctrl-C").get();
  w.mark_running(a, "s", 4).get();  // retried by the next run
  w.write_run(make_run(a, 0)).get();
  w.mark_running(b, "s", 1).get();
  w.mark_failed(b, "non_finite at step 1234, particle 7").get();
  EXPECT_THROW(w.mark_running(a, "s", 1).get(), Error);       // done runs stay done
  EXPECT_THROW(w.mark_interrupted(a, "late").get(), Error);
  EXPECT_EQ(w.failures().size(), 2u);
  EXPECT_THROW(w.close(), Error);

  Reader r(path);
  EXPECT_EQ(r.run_status(a), RunStatus::done);
  EXPECT_EQ(r.run_status(b), RunStatus::failed);
  EXPECT_EQ(r.run_status(c), RunStatus::pending);
  EXPECT_EQ(r.run_status("nope"), std::nullopt);
  EXPECT_EQ(r.runs_with_status(RunStatus::pending), std::vector<std::string>{c});
  EXPECT_EQ(r.runs_with_status(RunStatus::failed), std::vector<std::string>{b});
  EXPECT_EQ(r.done_among({c, a, "nope", b}), std::vector<std::string>{a});
  Connection& db = r.connection();
  EXPECT_EQ(db.query_int(fmt::format("SELECT attempts FROM runs WHERE run_id = '{}'", a)), 2);
  EXPECT_EQ(db.query_text(fmt::format("SELECT reason FROM runs WHERE run_id = '{}'", b)),
            "non_finite at step 1234, particle 7");
  expect_whole(db, a, 0);
}

TEST(DbWriter, RewritingARunReplacesItsRows) {
  TempDir dir;
  std::string path = dir.file("rewrite.db");
  {
    Writer w(path);
    w.register_study(make_study("r", 1)).get();
    w.write_run(make_run(run_id_for("r", 0), 3)).get();
    w.write_run(make_run(run_id_for("r", 0), 3)).get();
    // Registering the same study again adds no runs and keeps the result.
    w.register_study(make_study("r", 1)).get();
    w.close();
  }
  Connection c = open_read_only(path);
  expect_whole(c, run_id_for("r", 0), 3);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM runs"), 1);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM points"), 1);
  EXPECT_EQ(status_of(c, run_id_for("r", 0)), "done");
}

// A run without a pre-fracture has no outcome rows; its breakdown and
// balances live on the runs row. A non-finite value is refused whole.
TEST(DbWriter, RunLevelResultsNeedNoPrefracture) {
  TempDir dir;
  std::string path = dir.file("summary.db");
  {
    Writer w(path);
    w.register_study(make_study("s", 2)).get();
    RunRecord run = make_run(run_id_for("s", 0), 0);
    run.outcomes.clear();
    run.results.breakdown_pressure_Pa = 15.7e6;
    run.results.max_pressure_Pa = 16.1e6;
    run.results.injected_volume_m3 = 2e-6;
    run.results.mass_balance_error = 1e-15;
    run.results.cracks_tensile = 40;
    run.results.cracks_shear = 2;
    run.results.events = 7;
    w.write_run(std::move(run)).get();
    RunRecord bad = make_run(run_id_for("s", 1), 1);
    bad.results.energy_balance_error = std::nan("");
    EXPECT_THROW(w.write_run(std::move(bad)).get(), Error);
    EXPECT_THROW(w.close(), Error);
  }
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM outcomes"), 0);
  EXPECT_EQ(c.query_text(fmt::format(
                "SELECT printf('%.1f %.1f %g %d %d %d', breakdown_pressure_Pa / 1e6, "
                "max_pressure_Pa / 1e6, injected_volume_m3, cracks_tensile, cracks_shear, events) "
                "FROM run_results WHERE run_id = '{}'",
                run_id_for("s", 0))),
            "15.7 16.1 2e-06 40 2 7");
  EXPECT_EQ(c.query_int(fmt::format("SELECT energy_balance_error IS NULL FROM run_results "
                                    "WHERE run_id = '{}'", run_id_for("s", 0))),
            1);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM run_results"), 1);
  EXPECT_EQ(status_of(c, run_id_for("s", 1)), "pending");
}

// The field figures of a run (schema version 7, docs/decisions/0026): one
// field_results row with its magnitude table, beside the study's point in
// the field_runs view; rewriting replaces them; a non-finite figure refuses
// the run whole; a failed run keeps none.
FieldRecord field_of(std::int64_t events) {
  FieldRecord f;
  f.fault_class = "undecided";
  f.events = events;
  f.events_shear = 2;
  f.events_explosive = events - 3;
  f.events_implosive = 1;
  f.events_with_mw = events;
  f.shear_share = 2.0 / static_cast<double>(events);
  f.mw_min = -0.7;
  f.mw_max = 0.3;
  f.b_mc = -0.4;
  f.b_events = 20;  // under 50: no b-value
  f.max_pressure_Pa = 10.74e6;
  f.injected_volume_m3 = 10.8;
  f.injection_start_s = 0.61;
  f.half_length_cracks_m = 61.5;
  f.half_length_events_m = 58.0;
  f.half_length_fluid_m = 40.2;
  f.events_beyond_fault = 3;
  f.fault_fluid_m3 = 0.9;
  f.beyond_fault_fluid_m3 = 0.3;
  f.leaked_fluid_m3 = 1.2;
  f.leaked_share = 1.2 / 10.8;
  f.magnitudes = {{-0.7, 4, events}, {-0.6, 0, events - 4}, {-0.5, events - 4, events - 4}};
  return f;
}

TEST(DbWriter, FieldFiguresAreStoredPerRunAndQueryable) {
  TempDir dir;
  std::string path = dir.file("field.db");
  {
    Writer w(path);
    w.register_study(make_study("f", 4)).get();
    RunRecord a = make_run(run_id_for("f", 0), 0);
    a.field = field_of(26);
    w.write_run(a).get();
    a.field = field_of(27);  // written again: replaced, not added
    w.write_run(std::move(a)).get();
    w.write_run(make_run(run_id_for("f", 1), 1)).get();  // no fault: no field row
    RunRecord bad = make_run(run_id_for("f", 2), 2);
    bad.field = field_of(26);
    bad.field->leaked_fluid_m3 = std::nan("");
    EXPECT_THROW(w.write_run(std::move(bad)).get(), Error);
    RunRecord failed = make_run(run_id_for("f", 3), 3);
    failed.status = RunStatus::failed;
    failed.reason = "overpressure";
    failed.field = field_of(26);
    w.write_run(std::move(failed)).get();
    EXPECT_THROW(w.close(), Error);  // the NaN run's failure
  }
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM field_results"), 1);
  EXPECT_EQ(c.query_text(fmt::format(
                "SELECT printf('%s %d %d/%d/%d %.4f %.1f %.1f %d %.2f %.1f %.1f %.1f %d %.2f %.4f', fault_class, "
                "events, events_shear, events_explosive, events_implosive, shear_share, mw_min, mw_max, "
                "b_events, max_pressure_Pa / 1e6, half_length_cracks_m, half_length_events_m, "
                "half_length_fluid_m, events_beyond_fault, leaked_fluid_m3, leaked_share) "
                "FROM field_results WHERE run_id = '{}'",
                run_id_for("f", 0))),
            "undecided 27 2/24/1 0.0741 -0.7 0.3 20 10.74 61.5 58.0 40.2 3 1.20 0.1111");
  // Too few events for a fit: the b-value and its error are NULL, not 0.
  EXPECT_EQ(c.query_int("SELECT b_value IS NULL AND b_sigma IS NULL AND b_mc = -0.4 FROM field_results"), 1);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM field_magnitudes"), 3);
  EXPECT_EQ(c.query_int(fmt::format("SELECT sum(count) FROM field_magnitudes WHERE run_id = '{}'",
                                    run_id_for("f", 0))),
            27);
  EXPECT_EQ(c.query_text("SELECT group_concat(printf('%.1f:%d:%d', mw, count, cumulative), ' ') FROM "
                         "(SELECT * FROM field_magnitudes ORDER BY bin)"),
            "-0.7:4:27 -0.6:0:23 -0.5:23:23");
  // The view: the study's point beside its figures.
  EXPECT_EQ(c.query_text("SELECT printf('%s %d %s %d %.1f', study, point, status, events, leaked_fluid_m3) "
                         "FROM field_runs"),
            "f 0 done 27 1.2");
  EXPECT_EQ(status_of(c, run_id_for("f", 3)), "failed");
  EXPECT_EQ(status_of(c, run_id_for("f", 2)), "pending");  // refused whole
}

TEST(DbWriter, RegisteringAgainReplacesPointsAndKeepsOldTexts) {
  TempDir dir;
  std::string path = dir.file("again.db");
  {
    Writer w(path);
    w.register_study(make_study("z", 4)).get();
    StudyRecord edited = make_study("z", 2);
    edited.text += "# edited\n";
    w.register_study(edited).get();
    w.register_study(make_study("other", 3)).get();
    w.close();
  }
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM points WHERE study = 'z'"), 2);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM runs"), 4 + 3);  // runs belong to the database
  EXPECT_EQ(c.query_int("SELECT count(*) FROM study_texts"), 3);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM studies s JOIN study_texts t USING (text_id) "
                        "WHERE s.name = 'z' AND t.text LIKE '%# edited%'"),
            1);
}

TEST(DbWriter, CloseDrainsTheQueue) {
  TempDir dir;
  std::string path = dir.file("drain.db");
  constexpr std::int64_t kRuns = 60;
  {
    Writer w(path, {2, 10000});
    w.register_study(make_study("d", kRuns));
    for (std::int64_t i = 0; i < kRuns; ++i) w.write_run(make_run(run_id_for("d", i), i));
    w.close();  // no flush, no waiting on futures: close must still write all
  }
  Connection c = open_read_only(path);
  EXPECT_EQ(c.query_int("SELECT count(*) FROM runs WHERE status = 'done'"), kRuns);
  for (std::int64_t i = 0; i < kRuns; ++i) expect_whole(c, run_id_for("d", i), i);
}

TEST(DbWriter, ReadersWorkWhileTheWriterCommits) {
  TempDir dir;
  std::string path = dir.file("live.db");
  constexpr std::int64_t kRuns = 150;
  constexpr std::int64_t kExtra = 200;  // extra cracks per run: heavier commits
  Writer w(path, {4, 10000});
  w.register_study(make_study("live", kRuns)).get();

  std::atomic<bool> writing{true};
  std::atomic<int> reads{0}, partial_views{0}, torn{0};
  std::string reader_error;
  std::thread reader([&] {
    try {
      std::int64_t last_done = 0;
      while (writing.load()) {
        Reader r(path);
        StatusReport s = r.status();
        std::int64_t done = s.runs[static_cast<std::size_t>(RunStatus::done)];
        if (done < last_done) throw Error("done count went backwards");
        last_done = done;
        if (done > 0 && done < kRuns) ++partial_views;
        // Every run that reads as done has all of its rows.
        Statement q(r.connection(),
                    "SELECT r.run_id, (SELECT count(*) FROM cracks c WHERE c.run_id = r.run_id), "
                    "(SELECT count(*) FROM outcomes o WHERE o.run_id = r.run_id) "
                    "FROM runs r WHERE r.status = 'done'");
        while (q.step()) {
          std::string id = q.column_text(0);
          std::int64_t i = std::stoll(id.substr(id.rfind('-') + 1));
          if (q.column_int(1) != cracks_for(i) + kExtra || q.column_int(2) != 1) ++torn;
        }
        QueryResult m =
            run_query(path, "SELECT count(*) FROM interaction_map WHERE class IS NOT NULL");
        if (m.rows.size() != 1) throw Error("interaction_map count returned no row");
        ++reads;
      }
    } catch (const std::exception& e) {
      reader_error = e.what();
    }
  });
  for (std::int64_t i = 0; i < kRuns; ++i) {
    w.mark_running(run_id_for("live", i), "live", 1);
    RunRecord rec = make_run(run_id_for("live", i), i);
    for (std::int64_t k = 0; k < kExtra; ++k) rec.cracks.push_back(rec.cracks.front());
    w.write_run(std::move(rec));
    if (i == kRuns / 2) {
      // Make sure the reader has seen the study half done before going on.
      w.flush();
      for (int t = 0; t < 10000 && partial_views.load() == 0; ++t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  }
  w.close();
  writing = false;
  reader.join();
  EXPECT_EQ(reader_error, "");
  EXPECT_GT(reads.load(), 0);
  EXPECT_GT(partial_views.load(), 0);
  EXPECT_EQ(torn.load(), 0);
  std::printf("reader passes: %d, of which mid-study: %d\n", reads.load(), partial_views.load());
  EXPECT_EQ(count(path, "SELECT count(*) FROM runs WHERE status = 'done'"), kRuns);
  EXPECT_EQ(count(path, "SELECT count(*) FROM cracks"), [&] {
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < kRuns; ++i) n += cracks_for(i) + kExtra;
    return n;
  }());
}


// The object writer behind the outcome metrics (studies/run_record.cpp):
// members in call order, numbers as fmt writes them, null for what JSON
// cannot hold, so a NaN metric stores as null instead of failing the run
// (the writer refuses text that is not JSON, above).
TEST(JsonObject, WritesMembersInOrderAndNullForNonFinite) {
  EXPECT_EQ(JsonObject().str(), "{}");
  JsonObject o;
  o.add("s", "a\"b\n")
      .add("t", true)
      .add("f", false)
      .add("n", std::size_t{12})
      .add("neg", std::int64_t{-3})
      .add("d", 0.1)
      .add("whole", 2.0)
      .add("big", 1e21)
      .add("tiny", 5e-324)
      .add("nan", std::numeric_limits<double>::quiet_NaN())
      .add("inf", -std::numeric_limits<double>::infinity())
      .add("some", std::optional<double>(1.5))
      .add("none", std::optional<double>())
      .add("nan_opt", std::optional<double>(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(o.str(),
            "{\"s\":\"a\\\"b\\n\",\"t\":true,\"f\":false,\"n\":12,\"neg\":-3,\"d\":0.1,\"whole\":2,"
            "\"big\":1e+21,\"tiny\":5e-324,\"nan\":null,\"inf\":null,\"some\":1.5,\"none\":null,"
            "\"nan_opt\":null}");
}

// Nesting, for `scene --json`: an object, an array of objects (empty too),
// an explicit null.
TEST(JsonObject, NestsObjectsArraysAndNull) {
  std::vector<JsonObject> bins;
  bins.push_back(JsonObject().add("mw", 0.1).add("count", 2));
  bins.push_back(JsonObject().add("mw", 0.2).add("count", 1));
  JsonObject o;
  o.add("inner", JsonObject().add("a", 1).add("b", JsonObject()))
      .add("bins", bins)
      .add("none", std::vector<JsonObject>{})
      .add_null("sub");
  EXPECT_EQ(o.str(),
            "{\"inner\":{\"a\":1,\"b\":{}},\"bins\":[{\"mw\":0.1,\"count\":2},{\"mw\":0.2,"
            "\"count\":1}],\"none\":[],\"sub\":null}");
}

}  // namespace
}  // namespace fracmap::db
