#pragma once
// SLURM submissions recorded in the main database (schema version 5):
// which runs each array task owns, where its shard, log and exit code go,
// and the exact script and command. Written by `fracmap slurm submit` and
// `resubmit`, read by `slurm status`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/reader.h"

namespace fracmap::db {

struct TaskRun {
  std::int64_t point = 0;  // study point index
  std::string run_id;
};

struct SubmittedTask {
  int task = 0;            // SLURM_ARRAY_TASK_ID
  std::string shard;       // its shard database
  std::string log;         // standard output and error
  std::string exit_file;   // fracmap's exit code, written when it ends
  std::string command;     // the exact fracmap run command
  std::vector<TaskRun> runs;
};

struct Submission {
  std::int64_t id = 0;     // set by record_submission
  std::string job_id;      // array job id
  std::string study;       // registered name
  std::string study_file;  // absolute
  std::string fidelity;    // empty: the study's own
  std::string partition;   // empty: the cluster's default
  std::string time_limit;  // empty: the partition's default
  int cpus_per_task = 1;   // threads per run
  int runs_per_task = 1;
  std::string shard_dir;
  std::string script;      // verbatim
  std::optional<std::int64_t> resubmit_of;
  std::string submitted_utc;  // set by the database
  std::vector<SubmittedTask> tasks;
};

// Records `s` (one transaction) and returns its id.
std::int64_t record_submission(const std::string& db_path, const Submission& s);

// Every recorded submission, oldest first, with its tasks and their runs.
std::vector<Submission> read_submissions(Reader& reader);

}  // namespace fracmap::db
