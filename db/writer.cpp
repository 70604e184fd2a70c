#include "db/writer.h"

#include <sqlite3.h>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <variant>

#include <fmt/format.h>

#include "db/json_text.h"
#include "db/scene_json.h"
#include "db/schema.h"
#include "db/sqlite.h"

namespace fracmap::db {

namespace {

struct MarkRunning {
  std::string run_id, study;
  int threads;
};
struct MarkStopped {
  std::string run_id, reason;
  RunStatus status;  // interrupted or failed
};
struct Barrier {};

using Op = std::variant<StudyRecord, MarkRunning, MarkStopped, RunRecord, Barrier>;

}  // namespace

struct WriteResult::State {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::string error;  // empty: success

  void finish(std::string message) {
    {
      std::lock_guard lock(mutex);
      done = true;
      error = std::move(message);
    }
    cv.notify_all();
  }
};

void WriteResult::wait() const {
  if (!state_) return;
  std::unique_lock lock(state_->mutex);
  state_->cv.wait(lock, [&] { return state_->done; });
}

void WriteResult::get() const {
  wait();
  if (!state_) return;
  std::lock_guard lock(state_->mutex);
  if (!state_->error.empty()) throw Error(state_->error);
}

bool WriteResult::ready() const {
  if (!state_) return true;
  std::lock_guard lock(state_->mutex);
  return state_->done;
}

namespace {

struct Job {
  Op op;
  std::shared_ptr<WriteResult::State> done;
};

// Non-finite values never reach the database: they would turn into NULL (or
// an infinity) silently.
double finite(double v, std::string_view what) {
  if (!std::isfinite(v)) throw Error(fmt::format("non-finite value for {}: {}", what, v));
  return v;
}

void bind_optional(Statement& s, int i, const std::optional<double>& v, std::string_view what) {
  if (v) {
    s.bind(i, finite(*v, what));
  } else {
    s.bind_null(i);
  }
}

std::string libraries_json(const std::vector<std::pair<std::string, std::string>>& libs) {
  std::string out = "{";
  for (std::size_t i = 0; i < libs.size(); ++i) {
    if (i) out += ",";
    out += json_quote(libs[i].first) + ":" + json_quote(libs[i].second);
  }
  return out + "}";
}

// The writer thread's prepared statements, compiled once.
struct Statements {
  explicit Statements(const Connection& db);
  Statement insert_text, select_text, upsert_study, delete_points, insert_pending, insert_point;
  Statement insert_cell, select_cell, insert_number, select_number;
  Statement mark_running, mark_stopped, run_state;
  Statement update_run, insert_result, insert_outcome, insert_crack, insert_event, insert_sample,
      insert_snapshot, insert_field, insert_field_bin;
  std::vector<Statement> delete_children;
};

Statements::Statements(const Connection& db)
    : insert_text(db, "INSERT INTO study_texts(text) VALUES (?1) ON CONFLICT(text) DO NOTHING"),
      select_text(db, "SELECT text_id FROM study_texts WHERE text = ?1"),
      upsert_study(db, fmt::format(
          "INSERT INTO studies(name, text_id, scene_text_id, created_utc, updated_utc) "
          "VALUES (?1, ?2, ?3, {0}, {0}) "
          "ON CONFLICT(name) DO UPDATE SET text_id = excluded.text_id, "
          "scene_text_id = excluded.scene_text_id, updated_utc = excluded.updated_utc", kSqlNowUtc)),
      delete_points(db, "DELETE FROM points WHERE study = ?1"),
      insert_pending(db, fmt::format(
          "INSERT INTO runs(run_id, scene_json, status, created_utc) "
          "VALUES (?1, ?2, 'pending', {}) ON CONFLICT(run_id) DO NOTHING", kSqlNowUtc)),
      insert_point(db, "INSERT INTO points(study, idx, cell, axes_json, run_id) "
                       "VALUES (?1, ?2, ?3, ?4, ?5)"),
      insert_cell(db, fmt::format("INSERT INTO cells(study, cell, cell_key, axes_json) "
                                  "VALUES (?1, ?2, json_remove(?3, '{}'), ?4) ON CONFLICT DO NOTHING",
                                  scene_json::kSeed)),
      select_cell(db, fmt::format("SELECT cell FROM cells WHERE study = ?1 AND "
                                  "cell_key = json_remove(?2, '{}')", scene_json::kSeed)),
      insert_number(db, "INSERT INTO point_numbers(study, run_id, point, cell) "
                        "VALUES (?1, ?2, ?3, ?4) ON CONFLICT DO NOTHING"),
      select_number(db, "SELECT point, cell FROM point_numbers WHERE study = ?1 AND run_id = ?2"),
      mark_running(db, fmt::format(
          "UPDATE runs SET status = 'running', reason = NULL, attempts = attempts + 1, "
          "started_utc = {}, finished_utc = NULL, study = ?2, threads = ?3, "
          "study_text_id = (SELECT text_id FROM studies WHERE name = ?2) "
          "WHERE run_id = ?1 AND status <> 'done'", kSqlNowUtc)),
      mark_stopped(db, fmt::format(
          "UPDATE runs SET status = ?2, reason = ?3, finished_utc = {} "
          "WHERE run_id = ?1 AND status <> 'done'", kSqlNowUtc)),
      run_state(db, "SELECT status FROM runs WHERE run_id = ?1"),
      update_run(db, fmt::format(
          "UPDATE runs SET status = ?2, reason = ?3, wall_s = ?4, simulated_time_s = ?5, "
          "steps = ?6, particles = ?7, model_version = ?8, git_commit = ?9, compiler = ?10, "
          "libraries_json = ?11, host = ?12, threads = ?13, peak_memory_bytes = ?14, "
          "finished_utc = {} WHERE run_id = ?1", kSqlNowUtc)),
      insert_result(db,
          "INSERT INTO run_results(run_id, breakdown_pressure_Pa, max_pressure_Pa, "
          "injected_volume_m3, mass_balance_error, energy_balance_error, cracks_tensile, "
          "cracks_shear, events, fluid_at_walls_m3, fluid_enclosed_m3, borehole_relocations, "
          "cavitation, decided_at_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)"),
      insert_outcome(db,
          "INSERT INTO outcomes(run_id, prefracture, class, subtype, induced_cracks_beyond, "
          "reach_beyond_m, strands, offset_m, pressurised_fraction, fluid_volume_m3, "
          "band_tensile_cracks, band_shear_cracks, slip_m, reach_time_s, breakdown_pressure_Pa, "
          "max_pressure_Pa, injected_volume_m3, mass_balance_error, energy_balance_error, "
          "cracks_tensile, cracks_shear, metrics_json) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
          "?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22)"),
      insert_crack(db,
          "INSERT INTO cracks(run_id, seq, time_s, x_m, y_m, angle_rad, size_m, energy_J, type, "
          "in_band, a, b, bond) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)"),
      insert_event(db,
          "INSERT INTO events(run_id, seq, time_s, x_m, y_m, duration_s, n_cracks, n_tensile, "
          "n_shear, m11, m12, m22, m0_Nm_per_m, mw, type) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
          "?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)"),
      insert_sample(db,
          "INSERT INTO timeseries(run_id, seq, t_s, injection_pressure_Pa, injected_volume_m3, "
          "cracks_tensile, cracks_shear, events, boundary_work_J, fluid_work_J, strain_J, "
          "kinetic_J, damping_J, friction_J, released_J) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
          "?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)"),
      insert_snapshot(db,
          "INSERT INTO snapshots(run_id, seq, time_s, kind, encoding, payload) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6)"),
      insert_field(db,
          "INSERT INTO field_results(run_id, fault_class, events, events_shear, events_explosive, "
          "events_implosive, events_with_mw, shear_share, mw_min, mw_max, b_mc, b_events, b_value, "
          "b_sigma, b_a, max_pressure_Pa, injected_volume_m3, injection_start_s, half_length_cracks_m, "
          "half_length_events_m, half_length_fluid_m, events_beyond_fault, fault_fluid_m3, "
          "beyond_fault_fluid_m3, leaked_fluid_m3, leaked_share) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
          "?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25, ?26)"),
      insert_field_bin(db,
          "INSERT INTO field_magnitudes(run_id, bin, mw, count, cumulative) VALUES (?1, ?2, ?3, ?4, ?5)") {
  for (const char* table : kRunRowTables) {
    delete_children.emplace_back(db, fmt::format("DELETE FROM {} WHERE run_id = ?1", table));
  }
}

class Handler {
 public:
  explicit Handler(Connection& db) : db_(db), st_(db) {}

  void operator()(const StudyRecord& study);
  void operator()(const MarkRunning& m);
  void operator()(const MarkStopped& m);
  void operator()(const RunRecord& run);
  void operator()(const Barrier&) {}

  // Runs body inside BEGIN IMMEDIATE .. COMMIT; rolls back on any failure.
  template <class F>
  void transaction(F&& body) {
    db_.exec("BEGIN IMMEDIATE");
    try {
      body();
      db_.exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

 private:
  // Current status of a run, or empty when it is not in the database.
  std::string status_of(const std::string& run_id);
  void require_changed(const std::string& run_id, std::string_view action);

  Connection& db_;
  Statements st_;
};

std::string Handler::status_of(const std::string& run_id) {
  Statement& s = st_.run_state;
  s.bind(1, run_id);
  std::string status = s.step() ? s.column_text(0) : std::string{};
  s.reset();
  return status;
}

void Handler::require_changed(const std::string& run_id, std::string_view action) {
  if (sqlite3_changes(db_.handle()) > 0) return;
  std::string status = status_of(run_id);
  if (status.empty()) throw Error(fmt::format("{}: run {} is not registered", action, run_id));
  throw Error(fmt::format("{}: run {} is already {}", action, run_id, status));
}

void Handler::operator()(const StudyRecord& study) {
  transaction([&] {
    // The study file and, when its scene is a file, that file: both verbatim
    // in study_texts (one row per distinct text).
    auto text_id_of = [&](const std::string& text) {
      st_.insert_text.bind(1, text).run();
      Statement& sel = st_.select_text;
      sel.bind(1, text);
      if (!sel.step()) throw Error("study text vanished after insert");
      const std::int64_t id = sel.column_int(0);
      sel.reset();
      return id;
    };
    const std::int64_t text_id = text_id_of(study.text);
    st_.upsert_study.bind(1, study.name).bind(2, text_id);
    if (study.scene_text.empty()) {
      st_.upsert_study.bind_null(3);
    } else {
      st_.upsert_study.bind(3, text_id_of(study.scene_text));
    }
    st_.upsert_study.run();
    st_.delete_points.bind(1, study.name).run();
    for (const PointRecord& p : study.points) {
      st_.insert_pending.bind(1, p.run_id).bind(2, p.scene_json).run();
      // Numbers once given stay (docs/decisions/0019): a point or cell that
      // already has another number is a caller's error, not a renumbering.
      st_.insert_cell.bind(1, study.name).bind(2, p.cell).bind(3, p.scene_json).bind(4, p.axes_json)
          .run();
      Statement& sc = st_.select_cell;
      sc.bind(1, study.name).bind(2, p.scene_json);
      const std::int64_t cell = sc.step() ? sc.column_int(0) : -1;
      sc.reset();
      st_.insert_number.bind(1, study.name).bind(2, p.run_id).bind(3, p.index).bind(4, p.cell).run();
      Statement& sn = st_.select_number;
      sn.bind(1, study.name).bind(2, p.run_id);
      const bool known = sn.step();
      const std::int64_t point = known ? sn.column_int(0) : -1;
      const std::int64_t point_cell = known ? sn.column_int(1) : -1;
      sn.reset();
      if (cell != p.cell || point != p.index || point_cell != p.cell) {
        throw Error(fmt::format(
            "study {}: run {} is point {} of cell {} in the database, not point {} of cell {}",
            study.name, p.run_id, point, cell, p.index, p.cell));
      }
      st_.insert_point.bind(1, study.name).bind(2, p.index).bind(3, p.cell).bind(4, p.axes_json)
          .bind(5, p.run_id).run();
    }
  });
}

void Handler::operator()(const MarkRunning& m) {
  transaction([&] {
    st_.mark_running.bind(1, m.run_id).bind(2, m.study).bind(3, m.threads).run();
    require_changed(m.run_id, "mark running");
  });
}

void Handler::operator()(const MarkStopped& m) {
  transaction([&] {
    st_.mark_stopped.bind(1, m.run_id).bind(2, to_string(m.status)).bind(3, m.reason).run();
    require_changed(m.run_id, fmt::format("mark {}", to_string(m.status)));
  });
}

void Handler::operator()(const RunRecord& run) {
  if (run.status != RunStatus::done && run.status != RunStatus::failed) {
    throw Error(fmt::format("write run {}: status must be done or failed, not {}", run.run_id,
                            to_string(run.status)));
  }
  const std::string& id = run.run_id;
  transaction([&] {
    // Replace, never duplicate: a run written twice keeps one set of rows.
    for (Statement& del : st_.delete_children) del.bind(1, id).run();

    const Provenance& p = run.provenance;
    const Timings& t = run.timings;
    Statement& u = st_.update_run;
    u.bind(1, id).bind(2, to_string(run.status));
    if (run.reason.empty()) {
      u.bind_null(3);
    } else {
      u.bind(3, run.reason);
    }
    u.bind(4, finite(t.wall_s, "wall_s")).bind(5, finite(t.simulated_time_s, "simulated_time_s"))
        .bind(6, t.steps).bind(7, t.particles).bind(8, p.model_version).bind(9, p.git_commit)
        .bind(10, p.compiler).bind(11, libraries_json(p.libraries)).bind(12, p.host)
        .bind(13, p.threads).bind(14, p.peak_memory_bytes).run();
    require_changed(id, "write run");

    if (run.status == RunStatus::done) {
      const RunResults& sum = run.results;
      Statement& r = st_.insert_result;
      r.bind(1, id);
      bind_optional(r, 2, sum.breakdown_pressure_Pa, "breakdown_pressure_Pa");
      bind_optional(r, 3, sum.max_pressure_Pa, "max_pressure_Pa");
      bind_optional(r, 4, sum.injected_volume_m3, "injected_volume_m3");
      bind_optional(r, 5, sum.mass_balance_error, "mass_balance_error");
      bind_optional(r, 6, sum.energy_balance_error, "energy_balance_error");
      r.bind(7, sum.cracks_tensile).bind(8, sum.cracks_shear).bind(9, sum.events);
      bind_optional(r, 10, sum.fluid_at_walls_m3, "fluid_at_walls_m3");
      bind_optional(r, 11, sum.fluid_enclosed_m3, "fluid_enclosed_m3");
      if (sum.borehole_relocations) {
        r.bind(12, *sum.borehole_relocations);
      } else {
        r.bind_null(12);
      }
      if (sum.cavitation) {
        r.bind(13, static_cast<std::int64_t>(*sum.cavitation ? 1 : 0));
      } else {
        r.bind_null(13);
      }
      bind_optional(r, 14, sum.decided_at_s, "decided_at_s");
      r.run();
    }

    for (const OutcomeRecord& o : run.outcomes) {
      Statement& s = st_.insert_outcome;
      s.bind(1, id).bind(2, o.prefracture).bind(3, to_string(o.cls));
      if (o.subtype.empty()) {
        s.bind_null(4);
      } else {
        s.bind(4, o.subtype);
      }
      s.bind(5, o.induced_cracks_beyond).bind(6, finite(o.reach_beyond_m, "reach_beyond_m"))
          .bind(7, o.strands);
      bind_optional(s, 8, o.offset_m, "offset_m");
      s.bind(9, finite(o.pressurised_fraction, "pressurised_fraction"))
          .bind(10, finite(o.fluid_volume_m3, "fluid_volume_m3"))
          .bind(11, o.band_tensile_cracks).bind(12, o.band_shear_cracks)
          .bind(13, finite(o.slip_m, "slip_m"));
      bind_optional(s, 14, o.reach_time_s, "reach_time_s");
      bind_optional(s, 15, o.breakdown_pressure_Pa, "breakdown_pressure_Pa");
      s.bind(16, finite(o.max_pressure_Pa, "max_pressure_Pa"))
          .bind(17, finite(o.injected_volume_m3, "injected_volume_m3"));
      bind_optional(s, 18, o.mass_balance_error, "mass_balance_error");
      bind_optional(s, 19, o.energy_balance_error, "energy_balance_error");
      s.bind(20, o.cracks_tensile).bind(21, o.cracks_shear);
      if (o.metrics_json.empty()) {
        s.bind_null(22);
      } else {
        s.bind(22, o.metrics_json);
      }
      s.run();
    }

    std::int64_t seq = 0;
    for (const engine::Crack& c : run.cracks) {
      st_.insert_crack.bind(1, id).bind(2, seq++).bind(3, finite(c.time, "crack time"))
          .bind(4, finite(c.x, "crack x")).bind(5, finite(c.y, "crack y"))
          .bind(6, finite(c.angle, "crack angle")).bind(7, finite(c.size, "crack size"))
          .bind(8, finite(c.energy, "crack energy"))
          .bind(9, c.type == engine::CrackType::tensile ? "tensile" : "shear")
          .bind(10, std::int64_t{c.in_band}).bind(11, std::int64_t{c.a})
          .bind(12, std::int64_t{c.b}).bind(13, std::int64_t{c.bond}).run();
    }

    seq = 0;
    for (const EventRecord& e : run.events) {
      st_.insert_event.bind(1, id).bind(2, seq++).bind(3, finite(e.time_s, "event time"))
          .bind(4, finite(e.x_m, "event x")).bind(5, finite(e.y_m, "event y"))
          .bind(6, finite(e.duration_s, "event duration")).bind(7, e.n_cracks)
          .bind(8, e.n_tensile).bind(9, e.n_shear).bind(10, finite(e.m11, "m11"))
          .bind(11, finite(e.m12, "m12")).bind(12, finite(e.m22, "m22"))
          .bind(13, finite(e.m0_Nm_per_m, "m0")).bind(14, finite(e.mw, "mw"))
          .bind(15, to_string(e.type)).run();
    }

    seq = 0;
    for (const TimeSample& ts : run.timeseries) {
      Statement& s = st_.insert_sample;
      s.bind(1, id).bind(2, seq++).bind(3, finite(ts.t_s, "t_s"))
          .bind(4, finite(ts.injection_pressure_Pa, "injection_pressure_Pa"))
          .bind(5, finite(ts.injected_volume_m3, "injected_volume_m3"))
          .bind(6, ts.cracks_tensile).bind(7, ts.cracks_shear).bind(8, ts.events);
      bind_optional(s, 9, ts.boundary_work_J, "boundary_work_J");
      bind_optional(s, 10, ts.fluid_work_J, "fluid_work_J");
      bind_optional(s, 11, ts.strain_J, "strain_J");
      bind_optional(s, 12, ts.kinetic_J, "kinetic_J");
      bind_optional(s, 13, ts.damping_J, "damping_J");
      bind_optional(s, 14, ts.friction_J, "friction_J");
      bind_optional(s, 15, ts.released_J, "released_J");
      s.run();
    }

    if (run.field && run.status == RunStatus::done) {
      const FieldRecord& f = *run.field;
      Statement& s = st_.insert_field;
      s.bind(1, id).bind(2, f.fault_class).bind(3, f.events).bind(4, f.events_shear)
          .bind(5, f.events_explosive).bind(6, f.events_implosive).bind(7, f.events_with_mw)
          .bind(8, finite(f.shear_share, "shear_share"));
      bind_optional(s, 9, f.mw_min, "mw_min");
      bind_optional(s, 10, f.mw_max, "mw_max");
      bind_optional(s, 11, f.b_mc, "b_mc");
      s.bind(12, f.b_events);
      bind_optional(s, 13, f.b_value, "b_value");
      bind_optional(s, 14, f.b_sigma, "b_sigma");
      bind_optional(s, 15, f.b_a, "b_a");
      s.bind(16, finite(f.max_pressure_Pa, "field max_pressure_Pa"))
          .bind(17, finite(f.injected_volume_m3, "field injected_volume_m3"))
          .bind(18, finite(f.injection_start_s, "injection_start_s"))
          .bind(19, finite(f.half_length_cracks_m, "half_length_cracks_m"))
          .bind(20, finite(f.half_length_events_m, "half_length_events_m"))
          .bind(21, finite(f.half_length_fluid_m, "half_length_fluid_m"))
          .bind(22, f.events_beyond_fault)
          .bind(23, finite(f.fault_fluid_m3, "fault_fluid_m3"))
          .bind(24, finite(f.beyond_fault_fluid_m3, "beyond_fault_fluid_m3"))
          .bind(25, finite(f.leaked_fluid_m3, "leaked_fluid_m3"))
          .bind(26, finite(f.leaked_share, "leaked_share"))
          .run();
      seq = 0;
      for (const FieldMagnitudeBin& b : f.magnitudes) {
        st_.insert_field_bin.bind(1, id).bind(2, seq++).bind(3, finite(b.mw, "magnitude bin"))
            .bind(4, b.count).bind(5, b.cumulative).run();
      }
    }

    seq = 0;
    for (const SnapshotRecord& sn : run.snapshots) {
      Statement& s = st_.insert_snapshot;
      s.bind(1, id).bind(2, seq++).bind(3, finite(sn.time_s, "snapshot time")).bind(4, sn.kind)
          .bind(5, sn.binary ? "binary" : "json");
      if (sn.binary) {
        s.bind_blob(6, std::span(reinterpret_cast<const std::uint8_t*>(sn.payload.data()),
                                 sn.payload.size()));
      } else {
        s.bind(6, sn.payload);
      }
      s.run();
    }
  });
}

std::string describe(const Op& op) {
  struct V {
    std::string operator()(const StudyRecord& s) { return "register study " + s.name; }
    std::string operator()(const MarkRunning& m) { return "mark running " + m.run_id; }
    std::string operator()(const MarkStopped& m) {
      return fmt::format("mark {} {}", to_string(m.status), m.run_id);
    }
    std::string operator()(const RunRecord& r) { return "write run " + r.run_id; }
    std::string operator()(const Barrier&) { return "flush"; }
  };
  return std::visit(V{}, op);
}

std::string what(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

}  // namespace

struct Writer::Impl {
  Impl(const std::string& path, WriterOptions o)
      : options(o), db(open_for_write(path, {o.busy_timeout_ms, -1})) {
    if (options.queue_capacity == 0) options.queue_capacity = 1;
    thread = std::thread([this] { loop(); });
  }

  WriteResult push(Op op) {
    Job job{std::move(op), std::make_shared<WriteResult::State>()};
    WriteResult f(job.done);
    std::unique_lock lock(mutex);
    not_full.wait(lock, [&] { return closing || queue.size() < options.queue_capacity; });
    if (closing) throw Error("database writer is closed");
    queue.push_back(std::move(job));
    not_empty.notify_one();
    return f;
  }

  void loop() {
    // Statements are prepared on the writer thread, which owns the connection.
    std::unique_ptr<Handler> handler;
    std::string setup_error;
    try {
      handler = std::make_unique<Handler>(*db);
    } catch (const std::exception& e) {
      setup_error = e.what();
    }
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex);
        not_empty.wait(lock, [&] { return closing || !queue.empty(); });
        if (queue.empty()) break;  // closing and drained
        job = std::move(queue.front());
        queue.pop_front();
        not_full.notify_one();
      }
      try {
        if (!handler) throw Error("database writer could not start: " + setup_error);
        std::visit(*handler, job.op);
        job.done->finish({});
      } catch (...) {
        std::string message = fmt::format("{}: {}", describe(job.op), what(std::current_exception()));
        if (!std::holds_alternative<Barrier>(job.op)) {
          std::lock_guard lock(mutex);
          failed.push_back(message);
        }
        job.done->finish(std::move(message));
      }
    }
    handler.reset();  // finalize statements before the connection closes
  }

  void close() {
    std::lock_guard once(close_mutex);
    {
      std::lock_guard lock(mutex);
      closing = true;
    }
    not_empty.notify_all();
    not_full.notify_all();
    if (thread.joinable()) thread.join();
    db.reset();  // the last connection checkpoints the WAL on close
  }

  WriterOptions options;
  std::optional<Connection> db;
  std::thread thread;
  std::mutex close_mutex;
  mutable std::mutex mutex;
  std::condition_variable not_full, not_empty;
  std::deque<Job> queue;
  bool closing = false;
  std::vector<std::string> failed;
};

Writer::Writer(const std::string& path, WriterOptions options)
    : impl_(std::make_unique<Impl>(path, options)) {}

Writer::~Writer() {
  try {
    impl_->close();
  } catch (...) {
    // Destructors must not throw; close() is where failures are reported.
  }
}

WriteResult Writer::register_study(StudyRecord study) {
  return impl_->push(std::move(study));
}

WriteResult Writer::mark_running(std::string run_id, std::string study, int threads) {
  return impl_->push(MarkRunning{std::move(run_id), std::move(study), threads});
}

WriteResult Writer::mark_interrupted(std::string run_id, std::string reason) {
  return impl_->push(MarkStopped{std::move(run_id), std::move(reason), RunStatus::interrupted});
}

WriteResult Writer::mark_failed(std::string run_id, std::string reason) {
  return impl_->push(MarkStopped{std::move(run_id), std::move(reason), RunStatus::failed});
}

WriteResult Writer::write_run(RunRecord run) { return impl_->push(std::move(run)); }

void Writer::flush() {
  impl_->push(Barrier{}).wait();
}

void Writer::close() {
  impl_->close();
  std::vector<std::string> f = failures();
  if (!f.empty()) {
    throw Error(fmt::format("{} database write(s) failed; first: {}", f.size(), f.front()));
  }
}

std::vector<std::string> Writer::failures() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->failed;
}

}  // namespace fracmap::db
