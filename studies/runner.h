#pragma once
// The study runner (`fracmap run`): J concurrent runs x T threads per run.
//
// run_study registers the study and its points, skips the runs already
// `done`, and runs the rest longest-expected first, each inside its own
// tbb::task_arena of T threads (Scene::numerics.threads = T; not part of the
// run id). Workers never touch SQLite: every row goes through db::Writer.
// Specimens come from a SpecimenCache beside the database.
//
// Stopping: once callbacks.stop_requested() returns true, nothing new is
// dispatched and running runs stop at their next poll and are recorded
// `interrupted`. On start, `running` rows left by a runner that died (kill -9,
// second Ctrl-C) are marked `interrupted` and redone. A lock on the database
// file itself (an open-file-description lock on one byte past SQLite's) keeps
// two runners off one database, whatever path or link each uses.
//
// Outcomes: engine status ok -> `done`; interrupted -> `interrupted`; any
// other status (or an exception) -> `failed` with the reason. Provenance per
// run: build_info() + SQLite, host, threads, the run's wall time (specimen +
// simulation + record), peak memory (getrusage ru_maxrss: the whole
// process, so with J > 1 it is the peak over the concurrent runs).
//
// This module prints nothing: progress goes to the callbacks.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "db/records.h"
#include "studies/estimate.h"
#include "studies/run_record.h"
#include "studies/specimen_cache.h"
#include "studies/study.h"

namespace fracmap::study {

struct RunnerOptions {
  std::string db_path = "fracmap.db";
  int jobs = 1;                     // concurrent runs (J)
  int threads = 1;                  // threads per run (T)
  std::filesystem::path cache_dir;  // empty: SpecimenCache::dir_for_database(db_path)
  double progress_interval_s = 1.0; // cadence of callbacks.progress
  std::uint64_t poll_every = 500;   // steps between stop checks inside a run
  std::vector<std::size_t> points;  // point numbers to run (as the database numbers
                                    // them, studies/cells.h); empty: all
  std::size_t seeds_at_least = 0;   // `--seeds N`: the selected cells get at least N seeds
  std::size_t add_seeds = 0;        // `--add-seeds K`: the selected cells get K more
};

// Counts over the distinct runs of the study.
struct RunProgress {
  std::size_t total = 0;
  std::size_t done = 0;         // including those done before this invocation
  std::size_t running = 0;
  std::size_t failed = 0;       // in this invocation
  std::size_t interrupted = 0;  // in this invocation
  std::size_t pending = 0;      // not yet started
  double elapsed_s = 0.0;
  std::optional<double> eta_s;  // from measured run costs; empty until there are some
  bool stopping = false;        // a stop was requested
};

// One run of this invocation ended.
struct RunEvent {
  std::string run_id;
  std::size_t point = 0;        // its first point in the study
  std::size_t cell = 0;         // that point's cell and seed
  std::uint64_t seed = 0;
  std::string classes;          // done: its outcome per pre-fracture, "cross/single"
  db::RunStatus status = db::RunStatus::done;
  std::string reason;           // failed / interrupted: why
  double wall_s = 0.0;          // the run as the runner saw it
  double engine_s = 0.0;        // of which inside engine::simulate
};

struct RunnerCallbacks {
  std::function<bool()> stop_requested;                        // polled often; must be cheap
  // Once the runs to run are known, before any starts: their estimate
  // (studies/estimate.h); returning false runs nothing (RunSummary::refused).
  std::function<bool(const WallEstimate&)> planned;
  std::function<void(const RunProgress&)> progress;            // every progress_interval_s
  std::function<void(const RunEvent&, const RunProgress&)> finished;  // after each run
};

struct RunSummary {
  std::string study;
  std::size_t total = 0;         // distinct runs (of the selected points)
  std::size_t not_selected = 0;  // distinct runs outside RunnerOptions::points
  std::size_t already_done = 0;  // skipped
  std::size_t done = 0;          // computed now
  std::size_t failed = 0;
  std::size_t interrupted = 0;
  std::size_t not_started = 0;   // left pending by a stop
  std::size_t stale = 0;         // `running` rows of a dead runner, marked interrupted
  std::size_t added_seeds = 0;   // points added by seeds_at_least / add_seeds
  double wall_s = 0.0;           // the whole invocation
  double runs_wall_s = 0.0;      // sum over runs of RunEvent::wall_s
  double engine_s = 0.0;         // sum over runs of the engine's own simulate() time
  SpecimenCacheStats specimens;
  std::vector<RunEvent> failures;  // failed runs, in the order they ended
  std::vector<std::string> db_errors;  // database writes that failed (each also a failed run)
  bool stopped = false;
  bool refused = false;          // callbacks.planned said no: nothing ran
  WallEstimate estimate;         // of the runs this invocation had to run

  bool all_done() const { return already_done + done == total; }
};

// estimated_particle_steps (a scene's cost, for the order and the ETA): studies/estimate.h.

// The name a study is registered under: its own, or `NAME@FIDELITY` when
// `fidelity_override` changes the file's fidelity (so both run lists stay).
std::string registered_name(const Study& study, std::string_view file_fidelity);

// study_record (what registering a study writes): studies/run_record.h.

// Runs what is missing of `study`, numbered as the database numbers it
// (studies/cells.h). Throws db::Error / db::SchemaError when the database
// cannot be used, std::runtime_error when another runner holds it and
// std::invalid_argument when options.points names a point the study lacks.
RunSummary run_study(const Study& study, const RunnerOptions& options,
                     const RunnerCallbacks& callbacks = {});

}  // namespace fracmap::study
