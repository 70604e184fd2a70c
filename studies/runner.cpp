#include "studies/runner.h"

#include <fcntl.h>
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

#include "db/band_trace.h"
#include "db/reader.h"
#include "db/run_queries.h"
#include "studies/cells.h"
#include "db/snapshot_payload.h"
#include "db/sqlite_info.h"
#include "db/writer.h"
#include "engine/simulation.h"
#include "studies/build_info.h"
#include "studies/canonical.h"
#include "studies/field_rows.h"

namespace fracmap::study {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One writer per database file: an open-file-description lock on one byte
// of the database file itself, far past the bytes SQLite locks (its lock
// bytes sit at 1 GiB), so it follows the inode through symlinks, hard links
// and relative paths, never meets SQLite's own locks, and the kernel drops
// it when the process dies (a killed runner never leaves the file locked).
class RunnerLock {
 public:
  explicit RunnerLock(const std::string& db_path) {
    fd_ = ::open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      throw std::runtime_error(
          fmt::format("cannot open database '{}' for writing: {}", db_path, std::strerror(errno)));
    }
    struct flock byte {};
    byte.l_type = F_WRLCK;
    byte.l_whence = SEEK_SET;
    byte.l_start = kLockByte;
    byte.l_len = 1;
    if (::fcntl(fd_, F_OFD_SETLK, &byte) != 0) {
      const int err = errno;
      ::close(fd_);
      if (err == EAGAIN || err == EACCES) {
        throw std::runtime_error(fmt::format("another `fracmap run` is using database '{}'", db_path));
      }
      throw std::runtime_error(fmt::format("cannot lock database '{}': {}", db_path, std::strerror(err)));
    }
  }
  ~RunnerLock() { ::close(fd_); }
  RunnerLock(const RunnerLock&) = delete;
  RunnerLock& operator=(const RunnerLock&) = delete;

 private:
  static constexpr off_t kLockByte = off_t{1} << 62;
  int fd_ = -1;
};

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

std::string axes_json(const StudyPoint& p) {
  std::string out = "{";
  for (std::size_t i = 0; i < p.values.size(); ++i) {
    if (i) out += ",";
    out += json_quote(p.values[i].axis) + ":" + p.values[i].json;
  }
  return out + "}";
}

// Every metric behind an outcome that has no column of its own, and the
// rules that made it (docs/decisions/0016).
std::string outcome_metrics_json(const engine::PrefractureOutcome& o, const engine::SimulationResult& r) {
  const engine::PrefractureMetrics& m = o.metrics;
  auto opt = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? fmt::format("{}", *v) : std::string("null");
  };
  auto b = [](bool v) { return v ? "true" : "false"; };
  std::string j = fmt::format(
      "{{\"rules\":\"{}\",\"far_cracks\":{},\"tip_cracks\":{},\"hydraulic_cracks\":{},\"reached\":{},"
      "\"normal_stress_Pa\":{},\"shear_stress_Pa\":{},\"max_band_pressure_Pa\":{},\"band_shear_length_m\":{},"
      "\"cracks_before_injection\":{},\"events\":{},\"events_zero_moment\":{},"
      "\"particle_diameter_m\":{},\"injection_start_s\":{},\"final_pressurised_fraction\":{},"
      "\"pressurised_time_s\":{},",
      engine::kClassifyRules, m.far_cracks, m.tip_cracks, m.hydraulic_cracks, b(m.reached), m.normal_stress,
      m.shear_stress, m.max_band_pressure, m.band_shear_length, m.cracks_before_injection, r.events.size(),
      std::count_if(r.events.begin(), r.events.end(),
                    [](const engine::SeismicEvent& e) { return !std::isfinite(e.mw); }),
      r.particle_diameter, r.injection_start, m.final_pressurised_fraction, opt(m.pressurised_time));
  j += fmt::format(
      "\"arrival_along_m\":{},\"arrival_volume_m3\":{},\"time_after_arrival_s\":{},"
      "\"volume_after_arrival_m3\":{},\"dilation_time_s\":{},\"breakout_time_s\":{},\"arrest_time_s\":{},"
      "\"decision_time_s\":{},\"crossed_later\":{},\"settled\":{},\"front_plus_m\":{},\"front_minus_m\":{},"
      "\"away_pressure_Pa\":{},\"borehole_pressure_end_Pa\":{},\"band_fluid_fraction\":{},"
      "\"band_shear_after_arrival\":{},\"through_strands\":{},\"tip_strands\":{},\"decided_at_s\":{},"
      "\"front_needed_plus_m\":{},\"front_needed_minus_m\":{},\"band_reading\":\"{}\"}}",
      opt(m.arrival_along), m.arrival_volume, m.time_after_arrival, m.volume_after_arrival,
      opt(m.dilation_time), opt(m.breakout_time), opt(m.arrest_time), opt(m.decision_time),
      b(m.crossed_later), b(m.settled), m.front_plus, m.front_minus, m.away_pressure, m.borehole_pressure,
      opt(m.band_fluid_fraction), m.band_shear_after_arrival, m.through_strands, m.tip_strands,
      opt(r.decided_at), m.front_needed_plus, m.front_needed_minus, m.read_per_pore ? "pore" : "bin_mean");
  return j;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool finite_snapshot(const engine::Snapshot& s) {
  return std::isfinite(s.time) && all_finite(s.x) && all_finite(s.y) && all_finite(s.radius) &&
         all_finite(s.vx) && all_finite(s.vy) && all_finite(s.pressure);
}

db::TimeSample to_record(const engine::TimeSample& s, bool energy) {
  db::TimeSample t;
  t.t_s = s.time;
  t.injection_pressure_Pa = s.injection_pressure;
  t.injected_volume_m3 = s.injected_volume;
  t.cracks_tensile = s.cracks_tensile;
  t.cracks_shear = s.cracks_shear;
  t.events = s.events;
  if (energy) {
    t.boundary_work_J = s.boundary_work;
    t.fluid_work_J = s.fluid_work;
    t.strain_J = s.strain;
    t.kinetic_J = s.kinetic;
    t.damping_J = s.damping;
    t.friction_J = s.friction;
    t.released_J = s.released;
  }
  return t;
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
  db::RunRecord make_record(const Job& job, const engine::SimulationResult& r,
                            const db::SnapshotExtras& extras, std::string& error) const;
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
    j.specimen_key = engine::specimen_key(j.point->scene.material, j.point->scene.specimen);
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

db::RunRecord Runner::make_record(const Job& job, const engine::SimulationResult& r,
                                  const db::SnapshotExtras& extras, std::string& error) const {
  db::RunRecord rec;
  rec.run_id = job.point->run_id;
  rec.status = db::RunStatus::done;
  rec.timings.simulated_time_s = r.simulated_time;
  rec.timings.steps = static_cast<std::int64_t>(r.steps);
  rec.timings.particles = static_cast<std::int64_t>(r.particles);
  rec.provenance = provenance_;
  rec.provenance.peak_memory_bytes = peak_memory_bytes();
  rec.cracks = r.cracks;
  // Run-level results: their own row, and repeated on each outcome row.
  db::RunResults& sum = rec.results;
  if (job.point->scene.inject) {
    sum.breakdown_pressure_Pa = r.breakdown_pressure;
    sum.max_pressure_Pa = r.max_pressure;
    sum.injected_volume_m3 = r.injected_volume;
    sum.fluid_at_walls_m3 = r.fluid_at_walls;
    sum.fluid_enclosed_m3 = r.fluid_enclosed;
    sum.borehole_relocations = static_cast<std::int64_t>(r.borehole_relocations);
    sum.cavitation = r.cavitation;
    sum.decided_at_s = r.decided_at;
  }
  sum.mass_balance_error = r.mass_balance_error;
  sum.energy_balance_error = r.energy_balance_error;
  for (const engine::Crack& c : r.cracks) {
    (c.type == engine::CrackType::tensile ? sum.cracks_tensile : sum.cracks_shear) += 1;
  }
  sum.events = std::count_if(r.events.begin(), r.events.end(),
                             [](const engine::SeismicEvent& e) { return std::isfinite(e.mw); });
  for (std::size_t k = 0; k < r.outcomes.size(); ++k) {
    const engine::PrefractureOutcome& o = r.outcomes[k];
    const engine::PrefractureMetrics& m = o.metrics;
    db::OutcomeRecord out;
    out.prefracture = static_cast<int>(k);
    out.cls = static_cast<db::OutcomeClass>(static_cast<std::uint8_t>(o.cls));
    if (o.subtype != engine::CrossSubtype::none) out.subtype = std::string(engine::to_string(o.subtype));
    out.induced_cracks_beyond = static_cast<std::int64_t>(m.crossing_cracks);
    out.reach_beyond_m = m.far_reach;
    out.strands = static_cast<std::int64_t>(m.strands);
    out.offset_m = m.offset;
    out.pressurised_fraction = m.pressurised_fraction;
    out.fluid_volume_m3 = m.fluid_volume;
    out.band_tensile_cracks = static_cast<std::int64_t>(m.band_tensile);
    out.band_shear_cracks = static_cast<std::int64_t>(m.band_shear);
    out.slip_m = m.slip.value_or(m.band_shear_length);
    out.reach_time_s = m.time_reached;
    out.breakdown_pressure_Pa = sum.breakdown_pressure_Pa;
    out.max_pressure_Pa = r.max_pressure;
    out.injected_volume_m3 = r.injected_volume;
    out.mass_balance_error = sum.mass_balance_error;
    out.energy_balance_error = sum.energy_balance_error;
    out.cracks_tensile = sum.cracks_tensile;
    out.cracks_shear = sum.cracks_shear;
    out.metrics_json = outcome_metrics_json(o, r);
    rec.outcomes.push_back(std::move(out));
  }
  for (const engine::SeismicEvent& e : r.events) {
    // An event whose forces never changed has M0 = 0 and no magnitude; the
    // database stores finite values only (counted in the outcome metrics).
    if (!std::isfinite(e.mw)) continue;
    db::EventRecord ev;
    ev.time_s = e.time;
    ev.x_m = e.x;
    ev.y_m = e.y;
    ev.duration_s = e.duration;
    ev.n_tensile = static_cast<std::int64_t>(e.cracks_tensile);
    ev.n_shear = static_cast<std::int64_t>(e.cracks_shear);
    ev.n_cracks = ev.n_tensile + ev.n_shear;
    ev.m11 = e.m11;
    ev.m12 = e.m12;
    ev.m22 = e.m22;
    ev.m0_Nm_per_m = e.m0;
    ev.mw = e.mw;
    ev.type = static_cast<db::EventType>(static_cast<std::uint8_t>(e.type));
    rec.events.push_back(ev);
  }
  // The field figures (docs/decisions/0026): runs against a fault only.
  if (extras.has_centre) rec.field = field_record(job.point->scene, r, extras.centre_x, extras.centre_y);
  const bool energy = job.point->scene.outputs.energy;
  rec.timeseries.reserve(r.timeseries.size());
  for (const engine::TimeSample& s : r.timeseries) rec.timeseries.push_back(to_record(s, energy));
  for (const engine::Snapshot& s : r.snapshots) {
    if (!finite_snapshot(s)) {
      error = fmt::format("non-finite values in the snapshot at t = {} s", s.time);
      return rec;
    }
    rec.snapshots.push_back(db::snapshot_record(s, extras));
  }
  // For reclassification (fracmap classify): the final pore-pressure field
  // and the band traces.
  auto store_field = [&](const std::vector<engine::PressureSample>& samples, double time,
                         const char* kind) {
    engine::Snapshot at;
    at.time = time;
    at.cracks = static_cast<std::size_t>(
        std::count_if(r.cracks.begin(), r.cracks.end(),
                      [&](const engine::Crack& c) { return c.time - r.injection_start <= time; }));
    db::SnapshotExtras field;
    field.centre_x = extras.centre_x;
    field.centre_y = extras.centre_y;
    field.has_centre = extras.has_centre;
    field.domains.reserve(samples.size());
    for (const engine::PressureSample& d : samples) {
      if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.pressure) ||
          !std::isfinite(d.volume)) {
        error = fmt::format("non-finite values in the pressure field at t = {} s", time);
        return false;
      }
      field.domains.push_back({d.x, d.y, d.pressure, d.volume});
    }
    db::SnapshotRecord fr = db::snapshot_record(at, field);
    fr.kind = kind;
    rec.snapshots.push_back(std::move(fr));
    return true;
  };
  if (!r.final_pressure.empty()) {
    if (!store_field(r.final_pressure, r.final_pressure_time, db::kSnapshotKindFinalFluid)) return rec;
  }
  // Each pre-fracture's band trace: what the classification read.
  for (std::size_t k = 0; k < r.band_trace.size(); ++k) {
    if (r.band_trace[k].empty()) continue;
    db::SnapshotRecord tr;
    tr.time_s = r.band_trace[k].back().time;
    tr.kind = db::kSnapshotKindBandTrace;
    tr.binary = false;
    try {
      tr.payload = db::band_trace_json(k, r.band_trace[k]);
    } catch (const db::Error& e) {
      error = e.what();
      return rec;
    }
    rec.snapshots.push_back(std::move(tr));
  }
  return rec;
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
          cache_->get(scene.material, scene.specimen, threads_);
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
    db::RunRecord rec = make_record(job, result, extras, error);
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

db::StudyRecord study_record(const Study& study) {
  db::StudyRecord record;
  record.name = study.name;
  record.text = study.source_text;
  for (const StudyPoint& p : study.points) {
    record.points.push_back({static_cast<std::int64_t>(p.index), static_cast<std::int64_t>(p.cell),
                             axes_json(p), p.run_id, p.canonical_json});
  }
  return record;
}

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
