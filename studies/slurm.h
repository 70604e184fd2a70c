#pragma once
// Studies on a SLURM cluster (`fracmap slurm`, docs/decisions/0018): a job
// array whose task i runs its share of the pending runs with
// `fracmap run STUDY --points ... --db <shard dir>/<job>_<i>.db` into a shard
// database of its own (no SQLite file written by concurrent processes on a
// shared filesystem), all tasks sharing the main database's specimen cache.
// `fracmap merge` gathers the shards. The task's fracmap exit code goes to
// `<job>_<i>.exit` and its output to `<job>_<i>.log`, beside the shard.
// Each shard starts as a copy of the submission's numbering database (the
// study registered as the main database numbers it, seeds added by
// `submit --seeds` included), so `--points` means the same point in every
// shard and in the main database (docs/decisions/0027).
//
// The states of the submitted runs come from the main database (merged),
// the shards (done in a shard), squeue (pending, running) and the exit files
// (failed, with the code; lost when a task ended without one: cancelled,
// killed, its node lost).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "db/submissions.h"

namespace fracmap::study::slurm {

struct ScriptOptions {
  std::string fracmap;     // absolute path of the binary the tasks run
  std::string study_file;  // absolute
  std::string study;       // registered name
  std::string main_db;     // absolute
  std::string fidelity;    // empty: the study's own
  std::string shard_dir;   // absolute
  std::string cache_dir;   // absolute: the shared specimen cache
  std::string numbering_db;  // absolute: the database each shard starts as a copy of
  std::string partition;   // empty: the cluster's default
  std::string time_limit;  // HH:MM:SS or any sbatch --time; empty: the partition's
  int cpus_per_task = 1;   // threads per run (run -t)
};

// Tasks of up to `runs_per_task` runs each, in the order given.
std::vector<std::vector<db::TaskRun>> plan_tasks(const std::vector<db::TaskRun>& runs,
                                                 int runs_per_task);

// The sbatch script of the job array (one task per entry of `tasks`).
std::string job_script(const ScriptOptions& o, const std::vector<std::vector<db::TaskRun>>& tasks);

// Task `task` of array job `job_id`: its files and its exact command.
db::SubmittedTask task_record(const ScriptOptions& o, const std::string& job_id, int task,
                              std::vector<db::TaskRun> runs);

// A finished child process.
struct ProgramResult {
  bool started = false;  // false: it could not be executed (err says why)
  int exit_code = -1;
  std::string out, err;
};
// Runs argv[0] (looked up in PATH) with argv, capturing both streams.
ProgramResult run_program(const std::vector<std::string>& argv);

// `sbatch --parsable FILE`: the job id. Throws std::runtime_error with
// sbatch's own message when it fails.
std::string sbatch(const std::string& script_file);

// The states squeue reports for the tasks of array job `job_id` (e.g.
// "RUNNING", "CANCELLED"), by task id; empty once SLURM forgot the job.
// nullopt when squeue could not run (`error` says why).
std::optional<std::map<int, std::string>> queue_states(const std::string& job_id,
                                                       std::string& error);

enum class RunState { pending, running, done_in_shard, merged, failed, lost };
std::string_view to_string(RunState s);

// One submitted run as its latest submission sees it.
struct RunView {
  std::string run_id;
  std::int64_t point = 0;
  std::string study;
  std::int64_t submission = 0;
  std::string job_id;
  int task = 0;
  RunState state = RunState::pending;
  std::string detail;  // failed / lost: why and the log; done in shard: the shard
};

// States of every run of `submissions` (each in its latest one), in the
// order submitted. `warnings` gets what could not be asked (squeue missing).
std::vector<RunView> run_states(const std::string& main_db,
                                const std::vector<db::Submission>& submissions,
                                std::vector<std::string>& warnings);

}  // namespace fracmap::study::slurm
