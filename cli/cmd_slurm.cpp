// `fracmap slurm submit|status|resubmit`: a study as a SLURM job array of
// shard databases (studies/slurm.h), recorded in the main database.
//
//   submit STUDY --db MAIN [--fidelity F] [--seeds N] [--partition P] [--time T]
//          [--cpus-per-task N] [--runs-per-task K] [--shards DIR] [--dry-run]
//   status --db MAIN
//   resubmit --db MAIN [--partition P] [--time T] [--runs-per-task K] [--dry-run]
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/reader.h"
#include "db/run_queries.h"
#include "db/submissions.h"
#include "db/writer.h"
#include "studies/cells.h"
#include "studies/runner.h"
#include "studies/slurm.h"
#include "studies/specimen_cache.h"
#include "studies/study.h"

namespace fracmap::cli {

namespace {

namespace fs = std::filesystem;
using study::slurm::RunState;

struct SlurmArgs {
  std::string file;
  std::string db = "fracmap.db";
  std::string fidelity;
  std::string partition;
  std::string time_limit;
  int cpus_per_task = 1;
  int runs_per_task = 1;
  std::string shards;  // empty: <db>.shards
  std::size_t seeds = 0;  // submit --seeds N: every cell gets at least N seeds
  bool dry_run = false;
};

std::string absolute_path(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the fracmap binary (/proc/self/exe): " + ec.message());
  return p.string();
}

// Submissions recorded in `db`; none when the file does not exist yet.
std::vector<db::Submission> submissions_of(const std::string& db) {
  std::error_code ec;
  if (!fs::is_regular_file(db, ec)) return {};
  db::Reader reader(db);
  return db::read_submissions(reader);
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
}

// The numbering database the shards start from: `numbered` registered
// alone, closed whole (no -wal file left, so a plain copy is the database).
void write_numbering_db(const std::string& path, const db::StudyRecord& numbered) {
  db::Writer writer(path);
  writer.register_study(numbered).get();
  writer.close();
  std::error_code ec;
  if (fs::exists(path + "-wal", ec)) {
    throw std::runtime_error(fmt::format("{}: its write-ahead log was not folded in on close", path));
  }
}

// Writes the script and the numbering database, submits it and records the
// submission; with dry_run prints the script instead. `numbered`: the study
// as MAIN numbers it. Returns the exit code.
int submit_runs(study::slurm::ScriptOptions o, const std::vector<db::TaskRun>& runs,
                const db::StudyRecord& numbered, const SlurmArgs& a,
                std::optional<std::int64_t> resubmit_of, const std::string& main_db) {
  const auto tasks = study::slurm::plan_tasks(runs, a.runs_per_task);
  const std::string base =
      fmt::format("{}/submit-{}-{}", o.shard_dir, submissions_of(main_db).size() + 1, ::getpid());
  o.numbering_db = base + ".points.db";
  const std::string script = study::slurm::job_script(o, tasks);
  if (a.dry_run) {
    fmt::print("{}", script);
    fmt::print(stderr, "dry run: {} run(s) in {} task(s); nothing submitted or recorded\n",
               runs.size(), tasks.size());
    return kExitOk;
  }
  std::error_code ec;
  fs::create_directories(o.shard_dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create {}: {}", o.shard_dir, ec.message()));
  write_numbering_db(o.numbering_db, numbered);
  const std::string file = base + ".sh";
  {
    std::ofstream out(file);
    out << script;
    if (!out.flush()) throw std::runtime_error("cannot write " + file);
  }
  const std::string job = study::slurm::sbatch(file);
  db::Submission s;
  s.job_id = job;
  s.study = o.study;
  s.study_file = o.study_file;
  s.fidelity = o.fidelity;
  s.partition = o.partition;
  s.time_limit = o.time_limit;
  s.cpus_per_task = o.cpus_per_task;
  s.runs_per_task = a.runs_per_task;
  s.shard_dir = o.shard_dir;
  s.script = script;
  s.resubmit_of = resubmit_of;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    s.tasks.push_back(study::slurm::task_record(o, job, static_cast<int>(i), tasks[i]));
  }
  const std::int64_t id = db::record_submission(main_db, s);
  fmt::print("submitted job {} (submission {}): {} run(s) in {} task(s), script {}\n", job, id,
             runs.size(), tasks.size(), file);
  fmt::print("follow it with: fracmap slurm status --db {}\n", main_db);
  fmt::print("then:           fracmap merge {}/{}_*.db --db {}\n", o.shard_dir, job, main_db);
  return kExitOk;
}

// Runs already in flight or waiting in a shard: not submitted again.
std::set<std::string> in_flight(const std::string& main_db) {
  std::set<std::string> ids;
  const std::vector<db::Submission> subs = submissions_of(main_db);
  if (subs.empty()) return ids;
  std::vector<std::string> warnings;
  for (const auto& v : study::slurm::run_states(main_db, subs, warnings)) {
    if (v.state == RunState::pending || v.state == RunState::running ||
        v.state == RunState::done_in_shard) {
      ids.insert(v.run_id);
    }
  }
  print_warnings(warnings);
  return ids;
}

int submit_command(const SlurmArgs& a) {
  study::Study s = study::load_study(a.file, a.fidelity);
  if (!a.fidelity.empty()) s.name = study::registered_name(s, study::load_study(a.file).fidelity);
  const std::string main_db = absolute_path(a.db);
  study::slurm::ScriptOptions o;
  o.fracmap = self_executable();
  o.study_file = absolute_path(a.file);
  o.study = s.name;
  o.main_db = main_db;
  o.fidelity = a.fidelity;
  o.shard_dir = a.shards.empty() ? main_db + ".shards" : absolute_path(a.shards);
  o.cache_dir = study::SpecimenCache::dir_for_database(main_db).string();
  // `#SBATCH --output=` takes the folder unquoted and reads % as a pattern.
  if (o.shard_dir.find_first_of(" \t\n%") != std::string::npos) {
    throw UsageError(fmt::format("shard folder '{}': SLURM's --output cannot take a path with "
                                 "blanks or '%'; choose another with --shards DIR",
                                 o.shard_dir));
  }
  o.partition = a.partition;
  o.time_limit = a.time_limit;
  o.cpus_per_task = a.cpus_per_task;

  // The study as MAIN numbers it, with the seeds asked for (registered first,
  // so MAIN has the points and the pending runs the tasks fill); the shards
  // start from a copy of that numbering, so every point keeps MAIN's number.
  const study::SeedRequest seeds{a.seeds, 0, {}};
  std::error_code exists_ec;
  std::size_t added = 0;
  try {
    if (!a.dry_run) {
      db::Writer writer(main_db);
      {
        db::Reader reader(main_db);
        added = study::number_study(s, reader, seeds).added_seeds;
      }
      writer.register_study(study::study_record(s)).get();
      writer.close();
    } else if (fs::is_regular_file(main_db, exists_ec)) {
      db::Reader reader(main_db);
      added = study::number_study(s, reader, seeds).added_seeds;
    } else {
      added = study::number_study(s, seeds).added_seeds;
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());  // more runs than a study may have
  }
  if (added > 0) {
    fmt::print(stderr, "{} point(s) added by --seeds {} (new numbers; existing points keep theirs)\n",
               added, a.seeds);
  }
  // Distinct runs in MAIN's order, without those done or in flight.
  std::vector<std::string> ids;
  std::vector<db::TaskRun> candidates;
  std::set<std::string> seen;
  for (const study::StudyPoint& p : s.points) {
    if (!seen.insert(p.run_id).second) continue;
    candidates.push_back({static_cast<std::int64_t>(p.index), p.run_id});
    ids.push_back(p.run_id);
  }
  std::vector<std::optional<db::RunStatus>> status(ids.size());
  std::error_code ec;
  if (fs::is_regular_file(main_db, ec)) {
    db::Reader reader(main_db);
    status = db::statuses_of(reader, ids);
  }
  const std::set<std::string> flying = in_flight(main_db);
  std::vector<db::TaskRun> runs;
  std::size_t done = 0, queued = 0;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (status[i] == db::RunStatus::done) {
      ++done;
    } else if (flying.count(candidates[i].run_id)) {
      ++queued;
    } else {
      runs.push_back(candidates[i]);
    }
  }
  fmt::print(stderr, "study {}: {} runs: {} done in {}, {} submitted already, {} to submit\n",
             s.name, candidates.size(), done, main_db, queued, runs.size());
  if (runs.empty()) {
    fmt::print("nothing to submit\n");
    return kExitOk;
  }
  return submit_runs(o, runs, study::study_record(s), a, std::nullopt, main_db);
}

void print_states(const std::vector<study::slurm::RunView>& views, const std::string& main_db) {
  std::map<RunState, std::size_t> counts;
  for (const auto& v : views) {
    ++counts[v.state];
    std::string line = fmt::format("run {} point {:>4}  {}  job {}_{}  {}", v.run_id, v.point,
                                   v.study, v.job_id, v.task, study::slurm::to_string(v.state));
    if (!v.detail.empty()) line += ": " + v.detail;
    fmt::print("{}\n", line);
  }
  std::string total = fmt::format("{} submitted run(s):", views.size());
  for (RunState s : {RunState::merged, RunState::done_in_shard, RunState::running,
                     RunState::pending, RunState::failed, RunState::lost}) {
    total += fmt::format("  {} {}", study::slurm::to_string(s), counts[s]);
  }
  fmt::print("{}\n", total);
  if (counts[RunState::done_in_shard] > 0) {
    fmt::print("merge the done ones with: fracmap merge <shard>.db... --db {}\n", main_db);
  }
  if (counts[RunState::failed] + counts[RunState::lost] > 0) {
    fmt::print("submit the failed and lost ones again with: fracmap slurm resubmit --db {}\n", main_db);
  }
}

int status_command(const SlurmArgs& a) {
  const std::string main_db = absolute_path(a.db);
  db::Reader check(main_db);  // a missing or foreign file is an input error
  const std::vector<db::Submission> subs = db::read_submissions(check);
  if (subs.empty()) {
    fmt::print("no SLURM submissions recorded in {}\n", main_db);
    return kExitOk;
  }
  for (const db::Submission& s : subs) {
    fmt::print("submission {}: job {}, study {}, {} task(s), shards in {}, {}{}\n", s.id, s.job_id,
               s.study, s.tasks.size(), s.shard_dir, s.submitted_utc,
               s.resubmit_of ? fmt::format(", resubmits {}", *s.resubmit_of) : std::string());
  }
  std::vector<std::string> warnings;
  print_states(study::slurm::run_states(main_db, subs, warnings), main_db);
  print_warnings(warnings);
  return kExitOk;
}

int resubmit_command(const SlurmArgs& a, const CLI::App& cmd) {
  const std::string main_db = absolute_path(a.db);
  std::vector<db::Submission> subs;
  {
    db::Reader reader(main_db);
    subs = db::read_submissions(reader);
  }
  std::vector<std::string> warnings;
  const auto views = study::slurm::run_states(main_db, subs, warnings);
  print_warnings(warnings);
  // The failed and lost runs, grouped by the submission they were last in.
  std::map<std::int64_t, std::vector<db::TaskRun>> by_submission;
  for (const auto& v : views) {
    if (v.state == RunState::failed || v.state == RunState::lost) {
      by_submission[v.submission].push_back({v.point, v.run_id});
    }
  }
  if (by_submission.empty()) {
    fmt::print("nothing to resubmit: no failed or lost runs among {} submitted\n", views.size());
    return kExitOk;
  }
  const std::string exe = self_executable();
  int rc = kExitOk;
  for (const auto& [id, runs] : by_submission) {
    const db::Submission& old = *std::find_if(subs.begin(), subs.end(),
                                              [&](const db::Submission& s) { return s.id == id; });
    study::slurm::ScriptOptions o;
    o.fracmap = exe;
    o.study_file = old.study_file;
    o.study = old.study;
    o.main_db = main_db;
    o.fidelity = old.fidelity;
    o.shard_dir = old.shard_dir;
    o.cache_dir = study::SpecimenCache::dir_for_database(main_db).string();
    // The old submission's settings unless given again.
    o.partition = cmd.count("--partition") ? a.partition : old.partition;
    o.time_limit = cmd.count("--time") ? a.time_limit : old.time_limit;
    o.cpus_per_task = cmd.count("--cpus-per-task") ? a.cpus_per_task : old.cpus_per_task;
    SlurmArgs b = a;
    b.runs_per_task = cmd.count("--runs-per-task") ? a.runs_per_task : old.runs_per_task;
    fmt::print(stderr, "submission {} (job {}): {} failed or lost run(s)\n", id, old.job_id,
               runs.size());
    // The study as MAIN numbers it now (its seeds joined), for the new shards.
    study::Study s = study::load_study(old.study_file, old.fidelity);
    s.name = old.study;
    {
      db::Reader reader(main_db);
      study::number_study(s, reader, {});
    }
    std::set<std::string> have;
    for (const study::StudyPoint& p : s.points) have.insert(p.run_id);
    for (const db::TaskRun& r : runs) {
      if (!have.count(r.run_id)) {
        throw UsageError(fmt::format(
            "resubmit: run {} (point {}) is no longer a point of {} as {} reads it now (the file "
            "changed); run it with fracmap run, or restore the file",
            r.run_id, r.point, old.study, old.study_file));
      }
    }
    rc = std::max(rc, submit_runs(o, runs, study::study_record(s), b, id, main_db));
  }
  return rc;
}

void add_job_options(CLI::App* cmd, SlurmArgs& a, bool resubmit) {
  // resubmit: each unset option keeps the value of the run's old submission.
  auto dflt = [resubmit](const char* fresh) {
    return std::string(resubmit ? " (default: the old submission's)" : fresh);
  };
  cmd->add_option("--partition", a.partition, "SLURM partition" + dflt(" (default: the cluster's)"));
  cmd->add_option("--time", a.time_limit,
                  "Time limit per task, HH:MM:SS" + dflt(" (default: the partition's)"));
  auto* cpus = cmd->add_option("--cpus-per-task", a.cpus_per_task,
                               "CPUs per task = threads per run (run -t)" + dflt(""))
                   ->check(CLI::Range(1, 1024));
  auto* runs = cmd->add_option("--runs-per-task", a.runs_per_task,
                               "Runs each array task runs one after another" + dflt(""))
                   ->check(CLI::Range(1, 1000000));
  if (!resubmit) {
    cpus->capture_default_str();
    runs->capture_default_str();
  }
  cmd->add_flag("--dry-run", a.dry_run, "Print the job script; submit and record nothing");
}

}  // namespace

void add_slurm(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<SlurmArgs>();
  CLI::App* slurm = app.add_subcommand(
      "slurm", "Run a study on a SLURM cluster as a job array of shard databases");
  slurm->require_subcommand(1);
  slurm->footer(
      "Each array task runs its share of the pending runs with `fracmap run --points` into a\n"
      "shard database of its own (<shards>/<job>_<task>.db, beside its .log and .exit files),\n"
      "sharing MAIN's specimen cache; `fracmap merge` gathers the shards into MAIN. Every shard\n"
      "starts as a copy of the submission's <shards>/submit-N-PID.points.db, the study as MAIN\n"
      "numbers it (seeds of --seeds included), so a point number means the same run in MAIN,\n"
      "in the script and in every shard. The shard folder (default MAIN.shards) and MAIN's\n"
      "folder must be on disk the nodes share.");

  CLI::App* submit = slurm->add_subcommand(
      "submit", "Submit the runs of STUDY not yet done in MAIN (nor queued) as a job array");
  submit->add_option("STUDY", args->file, "Study file (TOML)")->required();
  submit->add_option("--db", args->db, "Main database (records the submission)")->capture_default_str();
  submit->add_option("--fidelity", args->fidelity,
                     "Fidelity instead of the study's, as for `fracmap run --fidelity`");
  submit->add_option("--seeds", args->seeds,
                     "Every cell (a point without its seed) gets at least N seeds, as `fracmap run "
                     "--seeds N` gives them: registered in MAIN first with their point numbers, "
                     "which the tasks' --points and the shards use")
      ->check(CLI::Range(1, 1000000));
  submit->add_option("--shards", args->shards, "Folder of the shards, logs and scripts (default: MAIN.shards)");
  add_job_options(submit, *args, false);
  submit->callback([args, &outcome] {
    with_db_errors([&] { outcome.exit_code = submit_command(*args); });
  });

  CLI::App* status = slurm->add_subcommand(
      "status", "States of the submitted runs: merged, done in shard, running, pending, failed, lost");
  status->add_option("--db", args->db, "Main database")->capture_default_str();
  status->callback([args, &outcome] {
    with_db_errors([&] { outcome.exit_code = status_command(*args); });
  });

  CLI::App* resubmit = slurm->add_subcommand(
      "resubmit", "Submit the failed and lost runs again (each with its old submission's settings)");
  resubmit->add_option("--db", args->db, "Main database")->capture_default_str();
  add_job_options(resubmit, *args, true);
  resubmit->callback([args, resubmit, &outcome] {
    with_db_errors([&] { outcome.exit_code = resubmit_command(*args, *resubmit); });
  });
}

}  // namespace fracmap::cli
