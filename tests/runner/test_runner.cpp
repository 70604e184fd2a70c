// The specimen cache and the runner, in process, on tiny mechanical scenes
// (30 mm box, ~140 disks, no fluid; about a second per genesis).
#include <atomic>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "db/reader.h"
#include "db/run_queries.h"
#include "db/sqlite.h"
#include "engine/genesis.h"
#include "studies/run_record.h"
#include "studies/runner.h"
#include "studies/diagnostics.h"
#include "studies/specimen_cache.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::study {
namespace {

using db::test::TempDir;

engine::SpecimenSpec tiny_spec(std::uint64_t seed = 1) {
  engine::SpecimenSpec s;
  s.width = 0.03;
  s.height = 0.03;
  s.radius_min = 0.8e-3;
  s.seed = seed;
  return s;
}

std::string study_text(const std::string& extra_overrides, const std::string& axes) {
  return R"([study]
name = "unit"
scene = "zhou2008-lab"
fidelity = "fast"
seeds = [1]

[overrides]
specimen.width_mm = 30
specimen.height_mm = 30
specimen.radius_min_mm = 0.8
borehole.radius_mm = 2
prefracture.distance_mm = 7
prefracture.half_length_mm = 5
prefracture.thickness_mm = 2
injection.enabled = false
)" + extra_overrides +
         "\n[axes]\n" + axes + "\n";
}

TEST(SpecimenCache, ConcurrentRequestsShareOneGenesis) {
  TempDir dir;
  const std::filesystem::path cache_dir = dir.file("specimens");
  SpecimenCache cache(cache_dir);
  const engine::Material m;
  const engine::SpecimenSpec spec = tiny_spec();
  constexpr int kThreads = 4;
  std::vector<std::shared_ptr<const engine::Specimen>> got(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i) {
    threads.emplace_back([&, i] { got[static_cast<std::size_t>(i)] = cache.get(m, spec); });
  }
  for (auto& t : threads) t.join();
  const SpecimenCacheStats st = cache.stats();
  EXPECT_EQ(st.generated, 1u);
  EXPECT_EQ(st.memory_hits, static_cast<std::size_t>(kThreads - 1));
  EXPECT_EQ(st.loaded, 0u);
  for (const auto& s : got) {
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s.get(), got[0].get());  // one object, not copies
  }
  EXPECT_GT(got[0]->particle_count(), 50u);
  const auto file = cache.file_for(engine::specimen_key(m, spec));
  EXPECT_TRUE(std::filesystem::is_regular_file(file));
  // No temporary file is left behind.
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(cache_dir)) ++entries;
  EXPECT_EQ(entries, 1u);

  // A second cache (another process, later) reads the file: same bytes.
  SpecimenCache again(cache_dir);
  auto loaded = again.get(m, spec);
  EXPECT_EQ(again.stats().loaded, 1u);
  EXPECT_EQ(again.stats().generated, 0u);
  EXPECT_EQ(engine::to_bytes(*loaded), engine::to_bytes(*got[0]));
}

TEST(SpecimenCache, CorruptOrForeignFilesAreRegenerated) {
  TempDir dir;
  const std::filesystem::path cache_dir = dir.file("specimens");
  const engine::Material m;
  const engine::SpecimenSpec spec = tiny_spec();
  const std::string key = engine::specimen_key(m, spec);
  std::vector<std::uint8_t> good;
  {
    SpecimenCache cache(cache_dir);
    good = engine::to_bytes(*cache.get(m, spec));
  }
  const auto file = SpecimenCache(cache_dir).file_for(key);
  // Truncated: half the bytes.
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(good.data()),
              static_cast<std::streamsize>(good.size() / 2));
  }
  {
    SpecimenCache cache(cache_dir);
    auto s = cache.get(m, spec);
    EXPECT_EQ(cache.stats().corrupt, 1u);
    EXPECT_EQ(cache.stats().generated, 1u);
    EXPECT_EQ(engine::to_bytes(*s), good);
  }
  // A valid specimen under the wrong key (another seed's file).
  {
    SpecimenCache other(cache_dir);
    const auto foreign = engine::to_bytes(*other.get(m, tiny_spec(2)));
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(foreign.data()),
              static_cast<std::streamsize>(foreign.size()));
  }
  {
    SpecimenCache cache(cache_dir);
    auto s = cache.get(m, spec);
    EXPECT_EQ(cache.stats().corrupt, 1u);
    EXPECT_EQ(engine::to_bytes(*s), good);
  }
  // The regenerated file is whole again.
  SpecimenCache last(cache_dir);
  last.get(m, spec);
  EXPECT_EQ(last.stats().loaded, 1u);
}

TEST(SpecimenCache, MemoryOnlyWithoutFolder) {
  SpecimenCache cache({});
  const engine::Material m;
  auto a = cache.get(m, tiny_spec());
  auto b = cache.get(m, tiny_spec());
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(cache.stats().generated, 1u);
  EXPECT_EQ(cache.stats().memory_hits, 1u);
}

TEST(Runner, EstimatesGrowWithParticlesAndInjectedTime) {
  engine::Scene small;
  small.specimen = tiny_spec();
  small.inject = false;
  engine::Scene big = small;
  big.specimen.radius_min = 0.4e-3;
  EXPECT_GT(estimated_particle_steps(big), 3.0 * estimated_particle_steps(small));
  engine::Scene injecting = small;
  injecting.inject = true;
  injecting.injection.duration = 1.0;
  EXPECT_GT(estimated_particle_steps(injecting), 10.0 * estimated_particle_steps(small));
}

TEST(Estimate, WallBudgetReadsSlurmTimesAndSaysWhatIsValid) {
  EXPECT_EQ(parse_wall_budget("01:30:00"), 5400.0);
  EXPECT_EQ(parse_wall_budget("2-00:00:01"), 2.0 * 86400.0 + 1.0);
  EXPECT_EQ(parse_wall_budget("90"), 90.0);
  EXPECT_EQ(parse_wall_budget("0"), std::nullopt);
  EXPECT_EQ(parse_wall_budget("00:00:00"), std::nullopt);
  for (const char* bad : {"", "1:30", "01:60:00", "-1", "1h", "2-", "2-5", "1:2:3:4", "a:b:c"}) {
    try {
      parse_wall_budget(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected HH:MM:SS, D-HH:MM:SS or a number of seconds"),
                std::string::npos);
    }
  }
  EXPECT_EQ(wall_text(5400.0), "01:30:00");
  EXPECT_EQ(wall_text(2.0 * 86400.0 + 61.0), "2-00:01:01");
}

TEST(Estimate, RateComesFromTheStudysRunsThenTheDatabaseThenTheConstant) {
  EXPECT_EQ(particle_step_rate({}, 1).measured_runs, 0u);
  EXPECT_EQ(particle_step_rate({}, 1).seconds_per_particle_step, kDefaultSecondsPerParticleStep);
  // Two runs: "a" of this study at 2 threads, "b" of another at 1.
  const std::vector<db::MeasuredCost> costs = {{"a", 10.0, 1000, 100, 2}, {"b", 4.0, 1000, 100, 1}};
  const Rate any = particle_step_rate(costs, 1);
  EXPECT_DOUBLE_EQ(any.seconds_per_particle_step, 4.0 / 1.0e5);  // b: the same thread count
  EXPECT_TRUE(any.same_threads);
  EXPECT_FALSE(any.per_estimate);
  const Rate own = particle_step_rate(costs, 1, {{"a", 5.0e5}});
  EXPECT_DOUBLE_EQ(own.seconds_per_particle_step, 10.0 / 5.0e5);  // a, per estimated step
  EXPECT_TRUE(own.per_estimate);
  EXPECT_FALSE(own.same_threads);
  EXPECT_EQ(own.measured_runs, 1u);
}

TEST(Estimate, WallTimeIsTheLongestLaneOfLongestFirst) {
  engine::Scene s;
  s.specimen = tiny_spec();
  s.inject = false;
  const Rate r{1.0 / estimated_particle_steps(s), 1, true, false};  // one second per run
  const std::vector<const engine::Scene*> five(5, &s);
  EXPECT_NEAR(estimate_wall(five, r, 1).wall_s, 5.0, 1e-9);
  EXPECT_NEAR(estimate_wall(five, r, 2).wall_s, 3.0, 1e-9);
  EXPECT_NEAR(estimate_wall(five, r, 8).wall_s, 1.0, 1e-9);
  EXPECT_EQ(estimate_wall(five, r, 2).runs, 5u);
  EXPECT_NEAR(estimate_wall(five, r, 2).particle_steps, 5.0 * estimated_particle_steps(s), 1e-6);
}

TEST(Runner, RegisteredNameNamesAnOverriddenFidelity) {
  Study s;
  s.name = "zhou2008";
  s.fidelity = "standard";
  EXPECT_EQ(registered_name(s, "standard"), "zhou2008");
  EXPECT_EQ(registered_name(s, "fast"), "zhou2008@standard");
}

TEST(Runner, FidelityOverrideChangesTheRunsAndUnknownNamesAreRefused) {
  const std::string text = R"([study]
name = "f"
scene = "zhou2008-lab"
fidelity = "fast"
[axes]
theta_deg = [30, 60]
)";
  const Study fast = load_study_text(text, "f.toml", ".");
  const Study standard = load_study_text(text, "f.toml", ".", "standard");
  EXPECT_EQ(fast.fidelity, "fast");
  EXPECT_EQ(standard.fidelity, "standard");
  ASSERT_EQ(standard.points.size(), 2u);
  EXPECT_LT(standard.points[0].scene.specimen.radius_min, fast.points[0].scene.specimen.radius_min);
  EXPECT_NE(standard.points[0].run_id, fast.points[0].run_id);
  EXPECT_EQ(registered_name(standard, fast.fidelity), "f@standard");
  EXPECT_EQ(load_study_text(text, "f.toml", ".", "fast").points[0].run_id, fast.points[0].run_id);
  EXPECT_THROW(load_study_text(text, "f.toml", ".", "nope"), InputError);
}

TEST(Runner, StopRequestEndsDispatchAndARerunFinishes) {
  TempDir dir;
  const Study study = load_study_text(study_text("", "theta_deg = [30, 60, 90]"), "unit.toml", ".");
  RunnerOptions o;
  o.db_path = dir.file("stop.db");
  std::atomic<bool> stop{false};
  RunnerCallbacks cb;
  cb.stop_requested = [&] { return stop.load(); };
  cb.finished = [&](const RunEvent&, const RunProgress& p) {
    EXPECT_EQ(p.total, 3u);
    stop = true;  // after the first run: nothing new may start
  };
  RunSummary r = run_study(study, o, cb);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.done, 1u);
  EXPECT_EQ(r.not_started, 2u);
  EXPECT_FALSE(r.all_done());
  {
    db::Reader reader(o.db_path);
    const db::StatusReport st = reader.status();
    EXPECT_EQ(st.runs[static_cast<std::size_t>(db::RunStatus::done)], 1);
    EXPECT_EQ(st.runs[static_cast<std::size_t>(db::RunStatus::pending)], 2);
  }
  stop = false;
  cb.finished = {};
  r = run_study(study, o, cb);
  EXPECT_EQ(r.already_done, 1u);
  EXPECT_EQ(r.done, 2u);
  EXPECT_TRUE(r.all_done());
  EXPECT_EQ(r.specimens.generated, 0u);  // the cache file from the first invocation
  EXPECT_EQ(r.specimens.loaded, 1u);
}

TEST(Runner, PlannedSeesTheEstimateAndItsRefusalRunsNothing) {
  TempDir dir;
  const Study study = load_study_text(study_text("", "theta_deg = [30, 60]"), "unit.toml", ".");
  RunnerOptions o;
  o.db_path = dir.file("plan.db");
  std::optional<WallEstimate> seen;
  RunnerCallbacks cb;
  cb.planned = [&](const WallEstimate& e) {
    seen = e;
    return false;
  };
  RunSummary r = run_study(study, o, cb);
  EXPECT_TRUE(r.refused);
  EXPECT_EQ(r.done, 0u);
  EXPECT_EQ(r.not_started, 2u);
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->runs, 2u);
  EXPECT_EQ(seen->rate.measured_runs, 0u);
  EXPECT_GT(seen->wall_s, 0.0);
  {
    db::Reader reader(o.db_path);
    EXPECT_EQ(reader.status().runs[static_cast<std::size_t>(db::RunStatus::pending)], 2);
  }
  // One run measured: the other's estimate comes at the study's own rate.
  o.points = {0};
  cb.planned = [](const WallEstimate&) { return true; };
  EXPECT_EQ(run_study(study, o, cb).done, 1u);
  o.points = {1};
  cb.planned = [&](const WallEstimate& e) {
    seen = e;
    return true;
  };
  r = run_study(study, o, cb);
  EXPECT_FALSE(r.refused);
  EXPECT_EQ(r.done, 1u);
  EXPECT_EQ(seen->runs, 1u);
  EXPECT_EQ(seen->rate.measured_runs, 1u);
  EXPECT_TRUE(seen->rate.per_estimate);
}

TEST(Runner, NumericalFailureIsFailedWithTheReason) {
  TempDir dir;
  // A forced step far above the critical one: the engine stops the run.
  const Study study = load_study_text(
      study_text("numerics.fixed_timestep = \"1 ms\"\n", "theta_deg = [30]"), "unit.toml", ".");
  RunnerOptions o;
  o.db_path = dir.file("fail.db");
  const RunSummary r = run_study(study, o);
  EXPECT_EQ(r.failed, 1u);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].reason.find("timestep_above_critical"), std::string::npos)
      << r.failures[0].reason;
  db::Reader reader(o.db_path);
  db::Statement q(reader.connection(), "SELECT status, reason, git_commit FROM runs");
  ASSERT_TRUE(q.step());
  EXPECT_EQ(q.column_text(0), "failed");
  EXPECT_NE(q.column_text(1).find("timestep_above_critical"), std::string::npos);
  EXPECT_FALSE(q.column_text(2).empty());  // provenance also for failed runs
}

TEST(Runner, SecondRunnerOnTheSameDatabaseIsRefused) {
  TempDir dir;
  const Study study = load_study_text(study_text("", "theta_deg = [30]"), "unit.toml", ".");
  RunnerOptions o;
  o.db_path = dir.file("lock.db");
  std::atomic<bool> inner_refused{false};
  RunnerCallbacks cb;
  cb.finished = [&](const RunEvent&, const RunProgress&) {
    try {
      run_study(study, o);
    } catch (const std::runtime_error& e) {
      inner_refused = std::string(e.what()).find("another `fracmap run`") != std::string::npos;
    }
  };
  run_study(study, o, cb);
  EXPECT_TRUE(inner_refused);
}

// Point number -> run id of the study, from the database.
std::map<std::int64_t, std::string> stored_points(const std::string& db, const std::string& study) {
  db::Reader reader(db);
  std::map<std::int64_t, std::string> out;
  for (const db::StoredPoint& p : reader.numbering(study).points) out[p.point] = p.run_id;
  return out;
}

TEST(Runner, SeedsMakeCellsAndAddingSeedsKeepsEveryNumber) {
  TempDir dir;
  auto text = [](const std::string& seeds) {
    std::string t = study_text("", "theta_deg = [30, 90]");
    t.replace(t.find("seeds = [1]"), 11, "seeds = " + seeds);
    return t;
  };
  RunnerOptions o;
  o.db_path = dir.file("seeds.db");
  const RunSummary first = run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), o);
  EXPECT_EQ(first.done, 6u);
  std::map<std::int64_t, std::string> before = stored_points(o.db_path, "unit");
  ASSERT_EQ(before.size(), 6u);
  {
    db::Reader reader(o.db_path);
    db::Statement q(reader.connection(),
                    "SELECT cell, runs, n_classified, group_concat(seed) FROM interaction_cells "
                    "JOIN (SELECT cell AS c, seed FROM interaction_map WHERE study = 'unit' "
                    "ORDER BY seed) ON c = cell WHERE study = 'unit' GROUP BY cell ORDER BY cell");
    for (int cell = 0; cell < 2; ++cell) {
      ASSERT_TRUE(q.step());
      EXPECT_EQ(q.column_int(0), cell);
      EXPECT_EQ(q.column_int(1), 3);  // three runs per cell
      EXPECT_EQ(q.column_int(2), 3);
      EXPECT_EQ(q.column_text(3), "1,2,3");
    }
    EXPECT_FALSE(q.step());
  }

  // One more seed for the cell of point 4 (theta 90) only: a new number, the rest unchanged.
  RunnerOptions add = o;
  add.add_seeds = 1;
  add.points = {4};
  const RunSummary added = run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), add);
  EXPECT_EQ(added.added_seeds, 1u);
  EXPECT_EQ(added.done, 1u);
  EXPECT_EQ(added.already_done, 1u);  // point 4 itself
  std::map<std::int64_t, std::string> after = stored_points(o.db_path, "unit");
  ASSERT_EQ(after.size(), 7u);
  for (const auto& [point, run] : before) EXPECT_EQ(after.at(point), run) << point;
  {
    db::Reader reader(o.db_path);
    EXPECT_EQ(reader.connection().query_int(
                  "SELECT cell * 100 + seed FROM interaction_map WHERE study = 'unit' AND point = 6"),
              104);
  }

  // The file now lists seed 4 too: theta 30 gets it as point 7; theta 90's stays point 6.
  const RunSummary four = run_study(load_study_text(text("[1, 2, 3, 4]"), "unit.toml", "."), o);
  EXPECT_EQ(four.done, 1u);
  EXPECT_EQ(four.already_done, 7u);
  // Back to the first file: the added seeds stay in the study, numbers and all.
  const RunSummary again = run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), o);
  EXPECT_EQ(again.total, 8u);
  EXPECT_EQ(again.done, 0u);
  std::map<std::int64_t, std::string> last = stored_points(o.db_path, "unit");
  ASSERT_EQ(last.size(), 8u);
  for (const auto& [point, run] : after) EXPECT_EQ(last.at(point), run) << point;
  {
    db::Reader reader(o.db_path);
    EXPECT_EQ(reader.connection().query_int(
                  "SELECT cell * 100 + seed FROM interaction_map WHERE study = 'unit' AND point = 7"),
              4);
    EXPECT_EQ(reader.connection().query_int(
                  "SELECT count(*) FROM interaction_cells WHERE study = 'unit' AND runs = 4"),
              2);
  }
  // A point the study lacks is refused before anything is registered.
  RunnerOptions bad = o;
  bad.points = {8};
  EXPECT_THROW(run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), bad),
               std::invalid_argument);
  // --seeds N: every cell gets at least N.
  RunnerOptions five = o;
  five.seeds_at_least = 5;
  const RunSummary at_least = run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), five);
  EXPECT_EQ(at_least.added_seeds, 2u);
  EXPECT_EQ(stored_points(o.db_path, "unit").size(), 10u);
  // A new cell between the two (theta 60): new numbers, every stored one unchanged.
  const std::map<std::int64_t, std::string> ten = stored_points(o.db_path, "unit");
  auto wider = [&](const std::string& seeds) {
    std::string t = text(seeds);
    t.replace(t.find("theta_deg = [30, 90]"), 20, "theta_deg = [30, 60, 90]");
    return t;
  };
  const RunSummary cell = run_study(load_study_text(wider("[1, 2, 3]"), "unit.toml", "."), o);
  EXPECT_EQ(cell.done, 3u);
  const std::map<std::int64_t, std::string> thirteen = stored_points(o.db_path, "unit");
  ASSERT_EQ(thirteen.size(), 13u);
  for (const auto& [point, run] : ten) EXPECT_EQ(thirteen.at(point), run) << point;
  {
    db::Reader reader(o.db_path);
    EXPECT_EQ(reader.connection().query_text(
                  "SELECT group_concat(point || ':' || seed) FROM (SELECT point, seed FROM "
                  "interaction_map WHERE study = 'unit' AND cell = 2 ORDER BY point)"),
              "10:1,11:2,12:3");
    EXPECT_EQ(reader.connection().query_int(
                  "SELECT count(*) FROM interaction_cells WHERE study = 'unit' AND theta_deg = 60"),
              1);
  }
  RunnerOptions huge = o;
  huge.seeds_at_least = kMaxStudyRuns;
  EXPECT_THROW(run_study(load_study_text(text("[1, 2, 3]"), "unit.toml", "."), huge),
               std::invalid_argument);
}

// The outcome metrics JSON of a fixed result, as stored in the outcomes
// table. The expected text is what the hand-built fmt::format of
// run_record.cpp (main at 0ba9388) wrote for this result, before it became
// a db::JsonObject: stored databases and their readers see the same bytes.
// Model 9 appended two keys (band_slip_m, band_opening_m) after them.
// The values cover what the formatting must keep: integers and fractions,
// large and tiny exponents, a negative, present, absent and non-finite
// optionals, both booleans and both band readings.
TEST(RunRecord, OutcomeMetricsJsonKeepsTheStoredText) {
  engine::SimulationResult r;
  r.particle_diameter = 0.00123;
  r.injection_start = 2.5;
  r.decided_at = 7.25e-3;
  engine::SeismicEvent finite_event;
  finite_event.mw = -3.5;
  engine::SeismicEvent zero_moment;
  zero_moment.mw = -std::numeric_limits<double>::infinity();
  r.events = {finite_event, zero_moment, finite_event};

  engine::PrefractureOutcome a;
  engine::PrefractureMetrics& m = a.metrics;
  m.far_cracks = 12;
  m.tip_cracks = 3;
  m.hydraulic_cracks = 40;
  m.reached = true;
  m.normal_stress = 13e6;
  m.shear_stress = -2.598076211353316e6;
  m.max_band_pressure = 14567890.123;
  m.band_shear_length = 0.1 + 0.2;
  m.cracks_before_injection = 0;
  m.final_pressurised_fraction = 1.0 / 3.0;
  m.pressurised_time = 0.5;
  m.arrival_along = -1.5e-3;
  m.arrival_volume = 1e-9;
  m.time_after_arrival = 1e21;
  m.volume_after_arrival = 2.0;
  m.dilation_time = 0.0;
  m.breakout_time = std::numeric_limits<double>::quiet_NaN();
  m.decision_time = 123456.789;
  m.crossed_later = true;
  m.settled = false;
  m.front_plus = 0.004;
  m.front_minus = 5e-324;
  m.away_pressure = 1.7976931348623157e308;
  m.borehole_pressure = 3e6;
  m.band_fluid_fraction = 0.25;
  m.band_shear_after_arrival = 7;
  m.through_strands = 2;
  m.tip_strands = 1;
  m.front_needed = 0.012;
  m.read_per_pore = true;
  m.slip = 2.5e-6;
  m.band_opening = 0.0;
  engine::PrefractureOutcome b;  // every optional absent, the defaults
  r.outcomes = {a, b};

  StudyPoint point;
  point.run_id = "run-golden";
  std::string error;
  const db::RunRecord rec = make_run_record(point, r, db::Provenance{}, db::SnapshotExtras{}, error);
  ASSERT_TRUE(error.empty()) << error;
  ASSERT_EQ(rec.outcomes.size(), 2u);
  EXPECT_EQ(rec.outcomes[0].metrics_json,
            "{\"rules\":\"fracmap-classify-4\",\"far_cracks\":12,\"tip_cracks\":3,"
            "\"hydraulic_cracks\":40,\"reached\":true,\"normal_stress_Pa\":13000000,"
            "\"shear_stress_Pa\":-2598076.211353316,\"max_band_pressure_Pa\":14567890.123,"
            "\"band_shear_length_m\":0.30000000000000004,\"cracks_before_injection\":0,\"events\":3,"
            "\"events_zero_moment\":1,\"particle_diameter_m\":0.00123,\"injection_start_s\":2.5,"
            "\"final_pressurised_fraction\":0.3333333333333333,\"pressurised_time_s\":0.5,"
            "\"arrival_along_m\":-0.0015,\"arrival_volume_m3\":1e-09,\"time_after_arrival_s\":1e+21,"
            "\"volume_after_arrival_m3\":2,\"dilation_time_s\":0,\"breakout_time_s\":null,"
            "\"arrest_time_s\":null,\"decision_time_s\":123456.789,\"crossed_later\":true,"
            "\"settled\":false,\"front_plus_m\":0.004,\"front_minus_m\":5e-324,"
            "\"away_pressure_Pa\":1.7976931348623157e+308,\"borehole_pressure_end_Pa\":3000000,"
            "\"band_fluid_fraction\":0.25,\"band_shear_after_arrival\":7,\"through_strands\":2,"
            "\"tip_strands\":1,\"decided_at_s\":0.00725,\"front_needed_m\":0.012,"
            "\"band_reading\":\"pore\",\"band_slip_m\":2.5e-06,\"band_opening_m\":0,"
            "\"intersection_along_m\":null,\"zone_lo_along_m\":null,\"zone_hi_along_m\":null}");
  EXPECT_EQ(rec.outcomes[1].metrics_json,
            "{\"rules\":\"fracmap-classify-4\",\"far_cracks\":0,\"tip_cracks\":0,"
            "\"hydraulic_cracks\":0,\"reached\":false,\"normal_stress_Pa\":0,\"shear_stress_Pa\":0,"
            "\"max_band_pressure_Pa\":0,\"band_shear_length_m\":0,\"cracks_before_injection\":0,"
            "\"events\":3,\"events_zero_moment\":1,\"particle_diameter_m\":0.00123,"
            "\"injection_start_s\":2.5,\"final_pressurised_fraction\":0,\"pressurised_time_s\":null,"
            "\"arrival_along_m\":null,\"arrival_volume_m3\":0,\"time_after_arrival_s\":0,"
            "\"volume_after_arrival_m3\":0,\"dilation_time_s\":null,\"breakout_time_s\":null,"
            "\"arrest_time_s\":null,\"decision_time_s\":null,\"crossed_later\":false,"
            "\"settled\":false,\"front_plus_m\":0,\"front_minus_m\":0,\"away_pressure_Pa\":0,"
            "\"borehole_pressure_end_Pa\":0,\"band_fluid_fraction\":null,"
            "\"band_shear_after_arrival\":0,\"through_strands\":0,\"tip_strands\":0,"
            "\"decided_at_s\":0.00725,\"front_needed_m\":0,\"band_reading\":\"bin_mean\","
            "\"band_slip_m\":null,\"band_opening_m\":null,\"intersection_along_m\":null,"
            "\"zone_lo_along_m\":null,\"zone_hi_along_m\":null}");

  // A metric that is not finite is null, not "nan" (which is not JSON: the
  // database writer refused the whole run).
  r.outcomes[0].metrics.normal_stress = std::numeric_limits<double>::quiet_NaN();
  r.outcomes[0].metrics.away_pressure = std::numeric_limits<double>::infinity();
  const db::RunRecord nan_rec = make_run_record(point, r, db::Provenance{}, db::SnapshotExtras{}, error);
  const std::string& nan_json = nan_rec.outcomes[0].metrics_json;
  EXPECT_NE(nan_json.find("\"normal_stress_Pa\":null,"), std::string::npos) << nan_json;
  EXPECT_NE(nan_json.find("\"away_pressure_Pa\":null,"), std::string::npos) << nan_json;
  EXPECT_EQ(nan_json.find("nan"), std::string::npos) << nan_json;
  EXPECT_EQ(nan_json.find("inf"), std::string::npos) << nan_json;
}

// The lock is on the database file, not its name: a hard link, a symlink
// and a relative path to the same file are refused while a runner holds it.
TEST(Runner, SecondRunnerThroughALinkIsRefused) {
  TempDir dir;
  const Study study = load_study_text(study_text("", "theta_deg = [30]"), "unit.toml", ".");
  { std::ofstream(dir.file("lock.db")); }  // an empty file is a new database
  std::filesystem::create_hard_link(dir.file("lock.db"), dir.file("hard.db"));
  std::filesystem::create_symlink(dir.file("lock.db"), dir.file("sym.db"));
  RunnerOptions o;
  o.db_path = dir.file("lock.db");
  std::vector<std::string> refused;
  RunnerCallbacks cb;
  cb.finished = [&](const RunEvent&, const RunProgress&) {
    for (const std::string& other : {dir.file("hard.db"), dir.file("sym.db"), dir.file("") + "/./lock.db"}) {
      RunnerOptions again = o;
      again.db_path = other;
      try {
        run_study(study, again);
      } catch (const std::runtime_error& e) {
        if (std::string(e.what()).find("another `fracmap run`") != std::string::npos) refused.push_back(other);
      }
    }
  };
  run_study(study, o, cb);
  EXPECT_EQ(refused.size(), 3u);
}

}  // namespace
}  // namespace fracmap::study
