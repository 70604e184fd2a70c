#include "studies/runner.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <oneapi/tbb/task_arena.h>

#include "db/reader.h"
#include "db/run_queries.h"
#include "studies/cells.h"
#include "db/snapshot_payload.h"
#include "db/sqlite_info.h"
#include "db/writer.h"
#include "engine/grading.h"
#include "engine/simulation.h"
#include "studies/build_info.h"
#include "studies/canonical.h"
#include "studies/run_record.h"
#include "studies/runner_lock.h"

namespace fracmap::study {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::int64_t peak_memory_bytes() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<std::int64_t>(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

// One distinct run of the study.
struct Job {
  const StudyPoint* point = nullptr;
  std::string specimen_key;
  double particle_steps = 0.0;
  double estimate_s = 0.0;  // particle_steps x seconds per particle-step
};

// What the main thread knows about a worker's current run.
struct Slot {
  std::atomic<int> job{-1};  // index into jobs, -1: idle
  std::atomic<double> fraction{0.0};
};

class Runner {
 public:
  Runner(const Study& study, const RunnerOptions& options, const RunnerCallbacks& callbacks)
      : study_(study), options_(options), callbacks_(callbacks),
        jobs_count_(std::max(1, options.jobs)), threads_(std::max(1, options.threads)) {}

  RunSummary run();

 private:
  bool stop_requested() const {
    if (stop_seen_.load(std::memory_order_relaxed)) return true;
    if (callbacks_.stop_requested && callbacks_.stop_requested()) {
      stop_seen_.store(true, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  void worker(std::size_t slot_index);
  RunEvent run_one(const Job& job, Slot& slot);
  RunProgress progress_locked() const;
  void prepare_jobs(db::Reader& reader);

  Study study_;                      // numbered by the database in run()
  std::vector<std::size_t> selection_;  // point numbers to run; empty: all
  const RunnerOptions& options_;
  const RunnerCallbacks& callbacks_;
  const int jobs_count_;
  const int threads_;
  Clock::time_point start_ = Clock::now();

  std::unique_ptr<db::Writer> writer_;
  std::unique_ptr<SpecimenCache> cache_;
  db::Provenance provenance_;

  std::vector<Job> jobs_;            // to run, longest first
  std::size_t total_ = 0, already_done_ = 0, not_selected_ = 0;
  bool have_measured_rate_ = false;  // from runs already in the database
  Rate rate_;

  mutable std::atomic<bool> stop_seen_{false};
  std::vector<std::unique_ptr<Slot>> slots_;

  mutable std::mutex mutex_;         // guards everything below
  std::condition_variable changed_;
  std::size_t next_ = 0;             // next job to dispatch
  std::size_t active_workers_ = 0;
  std::map<std::string, std::size_t> key_uses_;  // runs still needing each specimen
  double finished_estimate_s_ = 0.0, finished_actual_s_ = 0.0;  // done runs, this invocation
  RunSummary summary_;
};

void Runner::prepare_jobs(db::Reader& reader) {
  // Distinct runs in study order (validation forbids duplicates; be safe).
  std::vector<const StudyPoint*> distinct;
  std::set<std::string> seen;
  const std::set<std::size_t> selected(selection_.begin(), selection_.end());
  for (const StudyPoint& p : study_.points) {
    if (!seen.insert(p.run_id).second) continue;
    if (selected.empty() || selected.count(p.index)) {
      distinct.push_back(&p);
    } else {
      ++not_selected_;
    }
  }
  total_ = distinct.size();
  std::vector<std::string> ids;
  for (const StudyPoint* p : distinct) ids.push_back(p->run_id);
  const std::vector<std::optional<db::RunStatus>> status = db::statuses_of(reader, ids);
  const std::vector<db::MeasuredCost> costs = db::measured_costs(reader);
  std::set<std::string> measured;
  for (const db::MeasuredCost& c : costs) measured.insert(c.run_id);
  std::map<std::string, double> estimated;  // the study's measured runs, selected or not
  for (const StudyPoint& p : study_.points) {
    if (measured.count(p.run_id)) estimated[p.run_id] = estimated_particle_steps(p.scene);
  }
  rate_ = particle_step_rate(costs, threads_, estimated);
  have_measured_rate_ = rate_.measured_runs > 0;
  const double rate = rate_.seconds_per_particle_step;
  for (std::size_t i = 0; i < distinct.size(); ++i) {
    if (status[i] == db::RunStatus::done) {
      ++already_done_;
      continue;
    }
    Job j;
    j.point = distinct[i];
    j.specimen_key = engine::specimen_key(j.point->scene.material, engine::genesis_spec(j.point->scene));
    j.particle_steps = estimated_particle_steps(j.point->scene);
    j.estimate_s = j.particle_steps * rate;
    jobs_.push_back(std::move(j));
  }
  // Longest expected first; ties keep the study's order.
  std::stable_sort(jobs_.begin(), jobs_.end(),
                   [](const Job& a, const Job& b) { return a.estimate_s > b.estimate_s; });
  for (const Job& j : jobs_) ++key_uses_[j.specimen_key];
}

RunProgress Runner::progress_locked() const {
  RunProgress p;
  p.total = total_;
  p.done = already_done_ + summary_.done;
  p.failed = summary_.failed;
  p.interrupted = summary_.interrupted;
  p.elapsed_s = seconds_since(start_);
  p.stopping = stop_seen_.load(std::memory_order_relaxed);
  double remaining = 0.0;
  for (const auto& s : slots_) {
    const int j = s->job.load();
    if (j < 0) continue;
    ++p.running;
    const double f = std::clamp(s->fraction.load(), 0.0, 1.0);
    remaining += jobs_[static_cast<std::size_t>(j)].estimate_s * (1.0 - f);
  }
  p.pending = jobs_.size() - next_;
  for (std::size_t k = next_; k < jobs_.size(); ++k) remaining += jobs_[k].estimate_s;
  // Measured costs: the estimates are scaled by what this invocation's
  // finished runs really took against their estimates.
  const bool measured_here = finished_estimate_s_ > 0.0;
  if (measured_here || have_measured_rate_) {
    const double scale = measured_here ? finished_actual_s_ / finished_estimate_s_ : 1.0;
    const std::size_t left = p.running + p.pending;
    const double lanes = static_cast<double>(std::min<std::size_t>(
        static_cast<std::size_t>(jobs_count_), std::max<std::size_t>(left, 1)));
    p.eta_s = left == 0 ? 0.0 : remaining * scale / lanes;
  }
  return p;
}

RunEvent Runner::run_one(const Job& job, Slot& slot) {
  const auto t0 = Clock::now();
  const StudyPoint& p = *job.point;
  RunEvent ev;
  ev.run_id = p.run_id;
  ev.point = p.index;
  ev.cell = p.cell;
  ev.seed = p.seed;
  auto fail = [&](std::string reason) {
    ev.status = db::RunStatus::failed;
    ev.reason = std::move(reason);
    try {
      writer_->mark_failed(p.run_id, ev.reason).get();
    } catch (const std::exception& e) {
      ev.reason += fmt::format(" (and recording the failure failed: {})", e.what());
    }
  };
  try {
    writer_->mark_running(p.run_id, study_.name, threads_).get();
  } catch (const std::exception& e) {
    ev.status = db::RunStatus::failed;
    ev.reason = fmt::format("could not mark the run running: {}", e.what());
    ev.wall_s = seconds_since(t0);
    return ev;
  }

  engine::Scene scene = p.scene;
  scene.numerics.threads = threads_;
  engine::SimulationControl control;
  control.should_stop = [this] { return stop_requested(); };
  control.progress = [&slot](double f) { slot.fraction.store(f, std::memory_order_relaxed); };
  control.poll_every = std::max<std::uint64_t>(1, options_.poll_every);

  engine::SimulationResult result;
  db::SnapshotExtras extras;
  std::string exception;
  bool ran = false;
  // The run's own arena: its parallel loops never steal the other runs' work.
  tbb::task_arena arena(threads_);
  arena.execute([&] {
    try {
      std::shared_ptr<const engine::Specimen> specimen =
          cache_->get(scene.material, engine::genesis_spec(scene), threads_);
      // The borehole sits at the centre of the specimen's box (engine/simulation.cpp).
      extras.centre_x = 0.5 * (specimen->walls[engine::kLeft] + specimen->walls[engine::kRight]);
      extras.centre_y = 0.5 * (specimen->walls[engine::kBottom] + specimen->walls[engine::kTop]);
      extras.has_centre = true;
      if (stop_requested()) return;  // genesis cannot be stopped; the run can
      result = engine::simulate(scene, *specimen, control);
      ran = true;
    } catch (const std::exception& e) {
      exception = e.what();
    }
  });
  ev.engine_s = ran ? result.wall_s : 0.0;

  if (!exception.empty()) {
    fail("exception: " + exception);
  } else if (!ran || result.status == engine::RunStatus::interrupted) {
    ev.status = db::RunStatus::interrupted;
    ev.reason = ran ? "stopped by the user: " + result.reason
                    : std::string("stopped by the user before the simulation started");
    try {
      writer_->mark_interrupted(p.run_id, ev.reason).get();
    } catch (const std::exception& e) {
      ev.reason += fmt::format(" (recording it failed: {})", e.what());
    }
  } else {
    std::string error;
    db::Provenance provenance = provenance_;
    provenance.peak_memory_bytes = peak_memory_bytes();
    db::RunRecord rec = make_run_record(*job.point, result, provenance, extras, error);
    if (result.status != engine::RunStatus::ok) {
      rec.status = db::RunStatus::failed;
      rec.reason = result.reason.empty() ? std::string(engine::to_string(result.status))
                                         : result.reason;
      // Keep the figures of a run that went bad, not its partial rows.
      rec.cracks.clear();
      rec.timeseries.clear();
      rec.snapshots.clear();
    } else if (!error.empty()) {
      rec.status = db::RunStatus::failed;
      rec.reason = error;
      rec.cracks.clear();
      rec.timeseries.clear();
      rec.snapshots.clear();
    }
    ev.status = rec.status;
    ev.reason = rec.reason;
    if (rec.status == db::RunStatus::done) {
      for (const db::OutcomeRecord& o : rec.outcomes) {
        if (!ev.classes.empty()) ev.classes += ", ";
        ev.classes += std::string(db::to_string(o.cls)) + (o.subtype.empty() ? "" : "/" + o.subtype);
      }
    }
    rec.timings.wall_s = seconds_since(t0);
    try {
      writer_->write_run(std::move(rec)).get();
    } catch (const std::exception& e) {
      fail(fmt::format("recording the run failed: {}", e.what()));
    }
  }
  ev.wall_s = seconds_since(t0);
  return ev;
}

void Runner::worker(std::size_t slot_index) {
  Slot& slot = *slots_[slot_index];
  for (;;) {
    std::size_t k;
    {
      std::lock_guard lock(mutex_);
      if (stop_requested() || next_ >= jobs_.size()) break;
      k = next_++;
      slot.fraction.store(0.0);
      slot.job.store(static_cast<int>(k));
    }
    const Job& job = jobs_[k];
    RunEvent ev = run_one(job, slot);
    RunProgress snapshot;
    {
      std::lock_guard lock(mutex_);
      slot.job.store(-1);
      switch (ev.status) {
        case db::RunStatus::done:
          ++summary_.done;
          finished_estimate_s_ += job.estimate_s;
          finished_actual_s_ += ev.wall_s;
          break;
        case db::RunStatus::interrupted: ++summary_.interrupted; break;
        default:
          ++summary_.failed;
          summary_.failures.push_back(ev);
          break;
      }
      summary_.runs_wall_s += ev.wall_s;
      summary_.engine_s += ev.engine_s;
      if (--key_uses_[job.specimen_key] == 0) cache_->forget(job.specimen_key);
      snapshot = progress_locked();
    }
    if (callbacks_.finished) callbacks_.finished(ev, snapshot);
    changed_.notify_all();
  }
  {
    std::lock_guard lock(mutex_);
    --active_workers_;
  }
  changed_.notify_all();
}

RunSummary Runner::run() {
  const std::filesystem::path db_path(options_.db_path);
  // The database's folder must exist: a mistyped --db path is an error,
  // not a new folder tree (issue 19).
  const std::filesystem::path folder =
      db_path.has_parent_path() ? db_path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw std::runtime_error(fmt::format("cannot create the database {}: the folder {} does not exist",
                                         db_path.string(), folder.string()));
  }
  std::filesystem::path side = db_path;
  side += ".cache";
  std::filesystem::create_directory(side, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", side.string(), ec.message()));
  RunnerLock runner_lock(options_.db_path);

  writer_ = std::make_unique<db::Writer>(options_.db_path);
  cache_ = std::make_unique<SpecimenCache>(
      options_.cache_dir.empty() ? SpecimenCache::dir_for_database(db_path) : options_.cache_dir);

  const BuildInfo b = build_info();
  provenance_.model_version = b.model_version;
  provenance_.git_commit = b.git_commit;
  provenance_.compiler = fmt::format("{} ({})", b.compiler, b.build_type);
  provenance_.libraries = b.libraries;
  provenance_.libraries.emplace_back("SQLite", db::sqlite_version());
  provenance_.host = host_name();
  provenance_.threads = threads_;

  summary_.study = study_.name;
  {
    // We hold the lock: a `running` row belongs to a runner that died.
    db::Reader reader(options_.db_path);
    std::vector<db::WriteResult> stale;
    for (const std::string& id : reader.runs_with_status(db::RunStatus::running)) {
      stale.push_back(writer_->mark_interrupted(
          id, "the runner stopped without recording this run (killed or cancelled)"));
    }
    for (const db::WriteResult& w : stale) w.get();
    summary_.stale = stale.size();
  }
  {
    db::Reader reader(options_.db_path);
    const Numbered numbered = number_study(
        study_, reader, {options_.seeds_at_least, options_.add_seeds, options_.points});
    selection_ = numbered.selection;
    summary_.added_seeds = numbered.added_seeds;
  }
  writer_->register_study(study_record(study_)).get();
  {
    db::Reader reader(options_.db_path);
    prepare_jobs(reader);
  }
  summary_.total = total_;
  summary_.not_selected = not_selected_;
  summary_.already_done = already_done_;
  {
    std::vector<const engine::Scene*> scenes;
    for (const Job& j : jobs_) scenes.push_back(&j.point->scene);
    summary_.estimate = estimate_wall(scenes, rate_, jobs_count_);
  }
  if (callbacks_.planned && !jobs_.empty() && !callbacks_.planned(summary_.estimate)) {
    summary_.refused = true;
    summary_.not_started = jobs_.size();
    summary_.wall_s = seconds_since(start_);
    writer_->close();
    return summary_;
  }

  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(jobs_count_),
                                                    jobs_.size());
  for (std::size_t i = 0; i < workers; ++i) slots_.push_back(std::make_unique<Slot>());
  active_workers_ = workers;
  std::vector<std::thread> threads;
  threads.reserve(workers);
  for (std::size_t i = 0; i < workers; ++i) threads.emplace_back([this, i] { worker(i); });

  const auto interval = std::chrono::duration<double>(std::max(0.05, options_.progress_interval_s));
  auto next_report = Clock::now();
  for (;;) {
    RunProgress p;
    {
      std::unique_lock lock(mutex_);
      // Wake often enough to notice a stop request quickly.
      changed_.wait_for(lock, std::chrono::milliseconds(50),
                        [&] { return active_workers_ == 0; });
      if (active_workers_ == 0) break;
      if (Clock::now() < next_report) continue;
      p = progress_locked();
    }
    stop_requested();  // latch it for the progress line
    next_report = Clock::now() + std::chrono::duration_cast<Clock::duration>(interval);
    if (callbacks_.progress) callbacks_.progress(p);
  }
  for (std::thread& t : threads) t.join();

  {
    std::lock_guard lock(mutex_);
    summary_.stopped = stop_seen_.load();
    summary_.not_started = jobs_.size() - next_;
    summary_.specimens = cache_->stats();
    summary_.wall_s = seconds_since(start_);
    if (callbacks_.progress) callbacks_.progress(progress_locked());
  }
  // Every failed write was already turned into a failed run (or a lost
  // interruption mark, redone next time); list them rather than throw.
  summary_.db_errors = writer_->failures();
  try {
    writer_->close();
  } catch (const std::exception&) {
    if (summary_.db_errors.empty()) throw;
  }
  return summary_;
}

}  // namespace

std::string registered_name(const Study& study, std::string_view file_fidelity) {
  if (study.fidelity == file_fidelity) return study.name;
  return study.name + "@" + study.fidelity;
}

RunSummary run_study(const Study& study, const RunnerOptions& options,
                     const RunnerCallbacks& callbacks) {
  Runner runner(study, options, callbacks);
  return runner.run();
}

}  // namespace fracmap::study
