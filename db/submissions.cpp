#include "db/submissions.h"

#include <sqlite3.h>

#include <map>

#include <fmt/format.h>

#include "db/schema.h"
#include "db/sqlite.h"

namespace fracmap::db {

namespace {

void bind_text_or_null(Statement& s, int i, const std::string& v) {
  if (v.empty()) {
    s.bind_null(i);
  } else {
    s.bind(i, v);
  }
}

std::string text_or_empty(const Statement& s, int col) {
  return s.column_is_null(col) ? std::string() : s.column_text(col);
}

}  // namespace

std::int64_t record_submission(const std::string& db_path, const Submission& s) {
  Connection db = open_for_write(db_path);
  db.exec("BEGIN IMMEDIATE");
  try {
    Statement sub(db, fmt::format(
        "INSERT INTO slurm_submissions(job_id, study, study_file, fidelity, partition, time_limit, "
        "cpus_per_task, runs_per_task, tasks, shard_dir, script, resubmit_of, submitted_utc) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, {})", kSqlNowUtc));
    sub.bind(1, s.job_id).bind(2, s.study).bind(3, s.study_file);
    bind_text_or_null(sub, 4, s.fidelity);
    bind_text_or_null(sub, 5, s.partition);
    bind_text_or_null(sub, 6, s.time_limit);
    sub.bind(7, s.cpus_per_task).bind(8, s.runs_per_task)
        .bind(9, static_cast<std::int64_t>(s.tasks.size())).bind(10, s.shard_dir).bind(11, s.script);
    if (s.resubmit_of) {
      sub.bind(12, *s.resubmit_of);
    } else {
      sub.bind_null(12);
    }
    sub.run();
    const std::int64_t id = sqlite3_last_insert_rowid(db.handle());
    Statement task(db,
                   "INSERT INTO slurm_tasks(submission, task, shard, log, exit_file, command) "
                   "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    Statement run(db, "INSERT INTO slurm_task_runs(submission, task, point, run_id) VALUES (?1, ?2, ?3, ?4)");
    for (const SubmittedTask& t : s.tasks) {
      task.bind(1, id).bind(2, t.task).bind(3, t.shard).bind(4, t.log).bind(5, t.exit_file)
          .bind(6, t.command).run();
      for (const TaskRun& r : t.runs) run.bind(1, id).bind(2, t.task).bind(3, r.point).bind(4, r.run_id).run();
    }
    db.exec("COMMIT");
    return id;
  } catch (...) {
    sqlite3_exec(db.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<Submission> read_submissions(Reader& reader) {
  Connection& db = reader.connection();
  std::vector<Submission> out;
  std::map<std::int64_t, std::size_t> index;
  {
    Statement s(db,
                "SELECT submission, job_id, study, study_file, fidelity, partition, time_limit, "
                "cpus_per_task, runs_per_task, shard_dir, script, resubmit_of, submitted_utc "
                "FROM slurm_submissions ORDER BY submission");
    while (s.step()) {
      Submission x;
      x.id = s.column_int(0);
      x.job_id = s.column_text(1);
      x.study = s.column_text(2);
      x.study_file = s.column_text(3);
      x.fidelity = text_or_empty(s, 4);
      x.partition = text_or_empty(s, 5);
      x.time_limit = text_or_empty(s, 6);
      x.cpus_per_task = static_cast<int>(s.column_int(7));
      x.runs_per_task = static_cast<int>(s.column_int(8));
      x.shard_dir = s.column_text(9);
      x.script = s.column_text(10);
      if (!s.column_is_null(11)) x.resubmit_of = s.column_int(11);
      x.submitted_utc = s.column_text(12);
      index[x.id] = out.size();
      out.push_back(std::move(x));
    }
  }
  {
    Statement s(db,
                "SELECT submission, task, shard, log, exit_file, command FROM slurm_tasks "
                "ORDER BY submission, task");
    while (s.step()) {
      SubmittedTask t;
      t.task = static_cast<int>(s.column_int(1));
      t.shard = s.column_text(2);
      t.log = s.column_text(3);
      t.exit_file = s.column_text(4);
      t.command = s.column_text(5);
      out[index.at(s.column_int(0))].tasks.push_back(std::move(t));
    }
  }
  Statement s(db,
              "SELECT submission, task, point, run_id FROM slurm_task_runs "
              "ORDER BY submission, task, point");
  while (s.step()) {
    Submission& x = out[index.at(s.column_int(0))];
    const int task = static_cast<int>(s.column_int(1));
    for (SubmittedTask& t : x.tasks) {
      if (t.task == task) t.runs.push_back({s.column_int(2), s.column_text(3)});
    }
  }
  return out;
}

}  // namespace fracmap::db
