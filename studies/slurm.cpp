#include "studies/slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "db/run_queries.h"

namespace fracmap::study::slurm {

namespace {

// One word for bash: single quotes, a quote inside written '\''.
std::string sh_quote(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string points_list(const std::vector<db::TaskRun>& runs) {
  std::string out;
  for (const db::TaskRun& r : runs) {
    if (!out.empty()) out += ",";
    out += std::to_string(r.point);
  }
  return out;
}

// The task's `fracmap run` with the shard (without .db) and the point list
// as given: shell expansions in the script, values in the record. No wall
// budget of fracmap's own: the task's is SLURM's --time.
std::string run_command(const ScriptOptions& o, const std::string& shard, const std::string& points) {
  std::string cmd = fmt::format(
      "{} run {} --db {}.db --points {} --cache {} -t {} --max-wall 0 --no-report",
      sh_quote(o.fracmap), sh_quote(o.study_file), shard, points, sh_quote(o.cache_dir),
      o.cpus_per_task);
  if (!o.fidelity.empty()) cmd += " --fidelity " + sh_quote(o.fidelity);
  return cmd;
}

std::string job_name(std::string_view study) {
  std::string out = "fracmap-";
  for (char c : study) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.' || c == '@';
    out += ok ? c : '_';
  }
  return out;
}

std::string file_text(const std::string& path, bool& found) {
  std::ifstream in(path);
  found = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool waiting(std::string_view s) {
  return s == "PENDING" || s == "CONFIGURING" || s == "REQUEUED" || s == "REQUEUE_FED" ||
         s == "REQUEUE_HOLD" || s == "RESV_DEL_HOLD";
}

bool active(std::string_view s) {
  return s == "RUNNING" || s == "COMPLETING" || s == "SIGNALING" || s == "STAGE_OUT" ||
         s == "SUSPENDED" || s == "STOPPED" || s == "RESIZING";
}

}  // namespace

std::vector<std::vector<db::TaskRun>> plan_tasks(const std::vector<db::TaskRun>& runs,
                                                 int runs_per_task) {
  const std::size_t k = static_cast<std::size_t>(std::max(1, runs_per_task));
  std::vector<std::vector<db::TaskRun>> tasks;
  for (std::size_t i = 0; i < runs.size(); i += k) {
    tasks.emplace_back(runs.begin() + static_cast<std::ptrdiff_t>(i),
                       runs.begin() + static_cast<std::ptrdiff_t>(std::min(runs.size(), i + k)));
  }
  return tasks;
}

std::string job_script(const ScriptOptions& o, const std::vector<std::vector<db::TaskRun>>& tasks) {
  std::size_t runs = 0;
  std::size_t most = 0;
  for (const auto& t : tasks) {
    runs += t.size();
    most = std::max(most, t.size());
  }
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", job_name(o.study));
  s += fmt::format("#SBATCH --array=0-{}\n", tasks.empty() ? 0 : tasks.size() - 1);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", o.cpus_per_task);
  s += fmt::format("#SBATCH --output={}/%A_%a.log\n", o.shard_dir);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time_limit.empty()) s += fmt::format("#SBATCH --time={}\n", o.time_limit);
  s += fmt::format(
      "# Written by `fracmap slurm submit`: study {} ({}), {} run(s) in {} task(s) of up to {}.\n"
      "# Task i runs its points into its own shard database, <job>_<i>.db in {},\n"
      "# which starts as a copy of {} (the study as the main database numbers it);\n"
      "# the tasks share the specimen cache {}. Afterwards:\n"
      "#   fracmap merge {}/<job>_*.db --db {}\n",
      o.study, o.study_file, runs, tasks.size(), most, o.shard_dir, o.numbering_db, o.cache_dir,
      o.shard_dir, o.main_db);
  s += "set -u\n# Point numbers of each task, as the main database numbers them.\npoints=(\n";
  for (const auto& t : tasks) s += "  " + points_list(t) + "\n";
  s += ")\n";
  s += fmt::format("shard={}/\"${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\"\n",
                   sh_quote(o.shard_dir));
  // The shard starts numbered as the main database (a copy, renamed into
  // place whole); a requeued task keeps the shard it has.
  s += fmt::format(
      "if [[ ! -e \"$shard.db\" ]]; then\n"
      "  cp -- {} \"$shard.db.part\" && mv -- \"$shard.db.part\" \"$shard.db\" ||"
      " {{ echo 1 > \"$shard.exit\"; exit 1; }}\n"
      "fi\n",
      sh_quote(o.numbering_db));
  s += run_command(o, "\"$shard\"", "\"${points[$SLURM_ARRAY_TASK_ID]}\"") + "\n";
  s += "rc=$?\necho \"$rc\" > \"$shard.exit\"\nexit \"$rc\"\n";
  return s;
}

db::SubmittedTask task_record(const ScriptOptions& o, const std::string& job_id, int task,
                              std::vector<db::TaskRun> runs) {
  db::SubmittedTask t;
  t.task = task;
  const std::string base = fmt::format("{}/{}_{}", o.shard_dir, job_id, task);
  t.shard = base + ".db";
  t.log = base + ".log";
  t.exit_file = base + ".exit";
  t.command = run_command(o, sh_quote(base), points_list(runs));
  t.runs = std::move(runs);
  return t;
}

ProgramResult run_program(const std::vector<std::string>& argv) {
  ProgramResult r;
  int out[2], err[2], status_pipe[2];
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0 ||
      ::pipe2(status_pipe, O_CLOEXEC) != 0) {
    r.err = fmt::format("pipe: {}", std::strerror(errno));
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.err = fmt::format("fork: {}", std::strerror(errno));
    return r;
  }
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(err[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execvp(args[0], args.data());
    const int e = errno;  // tells the parent why exec failed
    [[maybe_unused]] const ssize_t w = ::write(status_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(out[1]);
  ::close(err[1]);
  ::close(status_pipe[1]);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[i]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  int exec_errno = 0;
  const bool exec_failed = ::read(status_pipe[0], &exec_errno, sizeof exec_errno) == sizeof exec_errno;
  ::close(status_pipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (exec_failed) {
    r.err = fmt::format("cannot run {}: {}", argv[0], std::strerror(exec_errno));
    return r;
  }
  r.started = true;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string sbatch(const std::string& script_file) {
  const ProgramResult r = run_program({"sbatch", "--parsable", script_file});
  auto trimmed = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
  };
  if (!r.started) throw std::runtime_error(r.err + " (is SLURM installed and in PATH?)");
  if (r.exit_code != 0) {
    throw std::runtime_error(fmt::format("sbatch {} failed (exit code {}): {}", script_file,
                                         r.exit_code, trimmed(r.err + r.out)));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  std::string id = trimmed(r.out);
  if (const auto nl = id.rfind('\n'); nl != std::string::npos) id = id.substr(nl + 1);
  if (const auto semi = id.find(';'); semi != std::string::npos) id.resize(semi);
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error(fmt::format("sbatch printed no job id: '{}'", trimmed(r.out)));
  }
  return id;
}

std::optional<std::map<int, std::string>> queue_states(const std::string& job_id,
                                                       std::string& error) {
  const ProgramResult r = run_program({"squeue", "--noheader", "--array", "--states=all",
                                       "--jobs=" + job_id, "--format=%i %T"});
  if (!r.started) {
    error = r.err;
    return std::nullopt;
  }
  std::map<int, std::string> states;
  // A job SLURM no longer knows is an error of squeue's: no states.
  if (r.exit_code != 0) return states;
  std::istringstream in(r.out);
  std::string id, state;
  while (in >> id >> state) {
    const std::string prefix = job_id + "_";
    if (id.rfind(prefix, 0) != 0) continue;
    const std::string task = id.substr(prefix.size());
    if (task.empty() || task.find_first_not_of("0123456789") != std::string::npos) continue;
    states[std::stoi(task)] = state;
  }
  return states;
}

std::string_view to_string(RunState s) {
  switch (s) {
    case RunState::pending: return "pending";
    case RunState::running: return "running";
    case RunState::done_in_shard: return "done in shard";
    case RunState::merged: return "merged";
    case RunState::failed: return "failed";
    case RunState::lost: return "lost";
  }
  return "?";
}

std::vector<RunView> run_states(const std::string& main_db,
                                const std::vector<db::Submission>& submissions,
                                std::vector<std::string>& warnings) {
  // Each run in its latest submission.
  struct Where {
    const db::Submission* sub;
    const db::SubmittedTask* task;
    std::int64_t point;
  };
  std::vector<std::string> order;
  std::map<std::string, Where> latest;
  for (const db::Submission& s : submissions) {
    for (const db::SubmittedTask& t : s.tasks) {
      for (const db::TaskRun& r : t.runs) {
        if (!latest.count(r.run_id)) order.push_back(r.run_id);
        latest[r.run_id] = {&s, &t, r.point};
      }
    }
  }
  std::vector<std::optional<db::RunStatus>> in_main;
  {
    db::Reader reader(main_db);
    in_main = db::statuses_of(reader, order);
  }
  std::map<std::string, std::optional<std::map<int, std::string>>> queues;  // by job id
  std::map<std::string, std::set<std::string>> shard_done;                 // by shard
  std::vector<RunView> out;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Where& w = latest.at(order[i]);
    RunView v;
    v.run_id = order[i];
    v.point = w.point;
    v.study = w.sub->study;
    v.submission = w.sub->id;
    v.job_id = w.sub->job_id;
    v.task = w.task->task;
    if (in_main[i] == db::RunStatus::done) {
      v.state = RunState::merged;
      out.push_back(std::move(v));
      continue;
    }
    if (!shard_done.count(w.task->shard)) {
      std::set<std::string>& done = shard_done[w.task->shard];
      std::error_code ec;
      if (std::filesystem::is_regular_file(w.task->shard, ec)) {
        try {
          db::Reader shard(w.task->shard);
          std::vector<std::string> ids;
          for (const db::TaskRun& r : w.task->runs) ids.push_back(r.run_id);
          for (std::string& id : shard.done_among(ids)) done.insert(std::move(id));
        } catch (const std::exception& e) {
          warnings.push_back(fmt::format("shard {}: {}", w.task->shard, e.what()));
        }
      }
    }
    if (shard_done[w.task->shard].count(v.run_id)) {
      v.state = RunState::done_in_shard;
      v.detail = w.task->shard;
      out.push_back(std::move(v));
      continue;
    }
    auto q = queues.find(v.job_id);
    if (q == queues.end()) {
      std::string error;
      q = queues.emplace(v.job_id, queue_states(v.job_id, error)).first;
      if (!q->second) warnings.push_back(fmt::format("queue state unknown: {}", error));
    }
    std::string state;
    if (q->second) {
      auto t = q->second->find(v.task);
      if (t != q->second->end()) state = t->second;
    }
    bool have_exit = false;
    const std::string exit_text = file_text(w.task->exit_file, have_exit);
    if (waiting(state)) {
      v.state = RunState::pending;
    } else if (active(state)) {
      v.state = RunState::running;
    } else if (have_exit) {
      const std::string code = exit_text.substr(0, exit_text.find_first_of("\r\n"));
      v.state = code == "0" ? RunState::lost : RunState::failed;
      v.detail = code == "0"
                     ? fmt::format("task ended with exit code 0 but the run is not done in its "
                                   "shard {}; log {}", w.task->shard, w.task->log)
                     : fmt::format("task exit code {}{}, log {}", code,
                                   state.empty() ? "" : " (" + state + ")", w.task->log);
    } else if (!state.empty()) {
      v.state = RunState::failed;
      v.detail = fmt::format("task {} without an exit code, log {}", state, w.task->log);
    } else {
      v.state = RunState::lost;
      v.detail = fmt::format("task not in the queue and left no exit code (cancelled, killed or "
                             "its node lost), log {}", w.task->log);
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace fracmap::study::slurm
