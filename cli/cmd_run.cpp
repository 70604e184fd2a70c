// `fracmap run FILE [--db PATH] [-j J] [-t T] [--fidelity NAME] [--points LIST] [--seeds N]
// [--add-seeds K] [--cache DIR] [--max-wall T] [--no-report]`:
// runs what is missing of a study (studies/runner.h) with a live progress
// line, then rewrites the study's report beside the database. Before any run
// starts it prints the estimate (studies/estimate.h) and refuses one above
// --max-wall.
//
// Ctrl-C once: no new runs start, running runs stop at their next check and
// are recorded `interrupted` (exit 130). Ctrl-C twice: exit at once; the runs
// stay `running` in the database and the next `run` redoes them.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "report/report.h"
#include "studies/runner.h"
#include "studies/study.h"

namespace fracmap::cli {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const auto total = static_cast<long long>(std::llround(s));
  if (total < 60) return fmt::format("{}s", total);
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, total / 60 % 60);
}

namespace {

inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report it

std::atomic<int> g_sigints{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free atomic");

void write_stderr(const char* s, std::size_t n) {
  // write(2) is async-signal-safe; its result is irrelevant here.
  [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, s, n);
}

extern "C" void on_sigint(int) {
  if (g_sigints.fetch_add(1) == 0) {
    static const char msg[] =
        "\nfracmap: stopping: no new runs; running runs stop at their next check "
        "(Ctrl-C again to cancel at once)\n";
    write_stderr(msg, sizeof msg - 1);
    return;
  }
  static const char msg[] =
      "\nfracmap: cancelled; unfinished runs stay 'running' and are redone by the next run\n";
  write_stderr(msg, sizeof msg - 1);
  ::_exit(kExitInterrupted);
}

// Installs the handler for the lifetime of the object.
class SigintGuard {
 public:
  SigintGuard() {
    g_sigints.store(0);
    struct sigaction sa {};
    sa.sa_handler = &on_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, &old_);
  }
  ~SigintGuard() { ::sigaction(SIGINT, &old_, nullptr); }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_ {};
};


std::string progress_text(const study::RunProgress& p) {
  std::string s = fmt::format("done {}/{}  running {}  failed {}  pending {}", p.done, p.total,
                              p.running, p.failed, p.pending);
  if (p.interrupted > 0) s += fmt::format("  interrupted {}", p.interrupted);
  s += "  ETA " + (p.eta_s ? duration_text(*p.eta_s) : std::string("--"));
  s += fmt::format("  [{}]", duration_text(p.elapsed_s));
  if (p.stopping) s += "  stopping";
  return s;
}

// Progress on stderr: one updating line on a terminal, plain lines otherwise.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool tty) : tty_(tty) {}

  void progress(const study::RunProgress& p) {
    std::lock_guard lock(mutex_);
    if (tty_) {
      fmt::print(stderr, "\r\033[K{}", progress_text(p));
      std::fflush(stderr);
      line_open_ = true;
      return;
    }
    // Plain output: a line every kPlainInterval at most.
    const auto now = std::chrono::steady_clock::now();
    if (now < next_plain_) return;
    next_plain_ = now + kPlainInterval;
    fmt::print(stderr, "progress: {}\n", progress_text(p));
  }

  void finished(const study::RunEvent& e, const study::RunProgress& p) {
    std::lock_guard lock(mutex_);
    std::string line = fmt::format("run {} (point {}, cell {}, seed {}) {}{} in {:.2f} s", e.run_id,
                                   e.point, e.cell, e.seed, db::to_string(e.status),
                                   e.classes.empty() ? std::string() : ": " + e.classes, e.wall_s);
    if (!e.reason.empty()) line += ": " + e.reason;
    if (tty_) {
      // Each finished run scrolls above the progress line.
      fmt::print(stderr, "\r\033[K{}\n", line);
      fmt::print(stderr, "\r\033[K{}", progress_text(p));
      std::fflush(stderr);
      line_open_ = true;
      return;
    }
    fmt::print(stderr, "{}  [{}]\n", line, progress_text(p));
  }

  void end_line() {
    std::lock_guard lock(mutex_);
    if (line_open_) fmt::print(stderr, "\n");
    line_open_ = false;
  }

 private:
  static constexpr std::chrono::seconds kPlainInterval{10};
  bool tty_;
  bool line_open_ = false;
  std::chrono::steady_clock::time_point next_plain_{};
  std::mutex mutex_;
};

struct RunArgs {
  std::string file;
  std::string db = "fracmap.db";
  int jobs = 1;
  int threads = 1;
  std::string fidelity;
  std::vector<std::size_t> points;
  std::size_t seeds = 0;
  std::size_t add_seeds = 0;
  bool no_report = false;
  std::string cache;
  std::string max_wall = study::wall_text(study::kDefaultMaxWallS);
};

std::size_t cell_count(const study::Study& s) {
  std::set<std::size_t> cells;
  for (const study::StudyPoint& p : s.points) cells.insert(p.cell);
  return cells.size();
}

// Rewrites the study's report beside the database; a failure is reported and
// leaves the run's exit code alone (the results are in the database).
void rewrite_report(const std::string& db, const std::string& study) {
  report::ReportOptions o;
  o.db_path = db;
  o.study = study;
  try {
    report::ReportSummary rs = report::build_report(o);
    fmt::print("report: {}\n", rs.index_html);
  } catch (const std::exception& e) {
    fmt::print(stderr, "report: not written: {}\n", e.what());
  }
}

int run_command(const RunArgs& a) {
  study::Study s = study::load_study(a.file, a.fidelity);
  if (!a.fidelity.empty()) s.name = study::registered_name(s, study::load_study(a.file).fidelity);

  std::optional<double> budget;
  try {
    budget = study::parse_wall_budget(a.max_wall);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  study::RunnerOptions options;
  options.points = a.points;
  options.seeds_at_least = a.seeds;
  options.add_seeds = a.add_seeds;
  options.db_path = a.db;
  options.jobs = a.jobs;
  options.threads = a.threads;
  options.cache_dir = a.cache;
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  options.progress_interval_s = tty ? 0.5 : 1.0;

  ProgressPrinter printer(tty);
  study::RunnerCallbacks callbacks;
  callbacks.stop_requested = [] { return g_sigints.load(std::memory_order_relaxed) > 0; };
  callbacks.progress = [&](const study::RunProgress& p) { printer.progress(p); };
  callbacks.planned = [&](const study::WallEstimate& e) {
    if (budget && e.wall_s > *budget) return false;
    fmt::print(stderr, "estimate: {}\n", study::describe(e, a.jobs, a.threads));
    return true;
  };
  callbacks.finished = [&](const study::RunEvent& e, const study::RunProgress& p) {
    printer.finished(e, p);
  };

  fmt::print(stderr, "study {}: {} points in {} cells, fidelity {}, database {}, {} x {} threads\n",
             s.name, s.points.size(), cell_count(s), s.fidelity, a.db, a.jobs, a.threads);
  study::RunSummary r;
  {
    SigintGuard guard;
    with_db_errors([&] {
      try {
        r = study::run_study(s, options, callbacks);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());  // --points naming a point the study lacks
      }
    });
  }
  printer.end_line();
  if (r.refused) {
    fmt::print(stderr,
               "refused: study {} is estimated at {}, above --max-wall {}: {}. Nothing was run (the "
               "study is registered, its runs pending). Run part of it (--points), more at once "
               "(-j), at a lower fidelity (--fidelity), or raise the budget (--max-wall HH:MM:SS, "
               "0 for none)\n",
               r.study, study::wall_text(r.estimate.wall_s), study::wall_text(*budget),
               study::describe(r.estimate, a.jobs, a.threads));
    return kExitUsage;
  }

  if (r.added_seeds > 0) {
    fmt::print(stderr, "{} point(s) added by --seeds / --add-seeds (new numbers; existing points "
               "keep theirs)\n", r.added_seeds);
  }
  if (r.stale > 0) {
    fmt::print(stderr, "{} run(s) left 'running' by an earlier runner were redone\n", r.stale);
  }
  fmt::print("study {}: {} runs: {} already done, {} done now, {} failed, {} interrupted, "
             "{} not started{}; {:.2f} s\n",
             r.study, r.total, r.already_done, r.done, r.failed, r.interrupted, r.not_started,
             r.not_selected ? fmt::format(" ({} more not selected by --points)", r.not_selected)
                            : std::string(),
             r.wall_s);
  const study::SpecimenCacheStats& c = r.specimens;
  fmt::print("specimens: {} generated, {} loaded from cache, {} shared in memory{}\n", c.generated,
             c.loaded, c.memory_hits,
             c.corrupt > 0 ? fmt::format(", {} corrupt cache file(s) regenerated", c.corrupt)
                           : std::string());
  for (const study::RunEvent& e : r.failures) {
    fmt::print(stderr, "failed: run {} (point {}): {}\n", e.run_id, e.point, e.reason);
  }
  for (const std::string& e : r.db_errors) fmt::print(stderr, "database: {}\n", e);
  if (!a.no_report && r.db_errors.empty()) rewrite_report(a.db, r.study);

  if (r.failed > 0 || !r.db_errors.empty()) return kExitRuntime;
  if (r.all_done()) return kExitOk;
  return r.stopped ? kExitInterrupted : kExitRuntime;
}

}  // namespace

void add_run(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run what is missing of a study: J concurrent runs x T threads, results in the database");
  cmd->add_option("FILE", args->file, "Study or scene file (TOML)")->required();
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_option("-j,--jobs", args->jobs, "Concurrent runs")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_option("-t,--threads", args->threads, "Threads per run")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  cmd->add_option("--fidelity", args->fidelity,
                  "Fidelity instead of the study's (draft, fast, standard, paper); the study is then "
                  "recorded as NAME@FIDELITY");
  cmd->add_option("--points", args->points,
                  "Run only these points (comma list of point numbers: as the database numbers them, "
                  "which the report and the interaction_map view show; for a study not yet in the "
                  "database, as `fracmap expand` numbers them); the others stay registered and "
                  "pending. With --seeds / --add-seeds: the cells of these points get the seeds")
      ->delimiter(',');
  cmd->add_option("--seeds", args->seeds,
                  "Every cell (a point without its seed; with --points, their cells) gets at least N "
                  "seeds: the next integers above its largest. Added seeds stay in the study; "
                  "existing points keep their numbers")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--add-seeds", args->add_seeds,
                  "Every cell (with --points, their cells) gets K more seeds, as --seeds does")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--cache", args->cache,
                  "Specimen cache folder, may be shared by concurrent runs on other databases "
                  "(default: <db>.cache/specimens)");
  cmd->add_option("--max-wall", args->max_wall,
                  "Wall-time budget of this invocation: the estimate printed before the runs start "
                  "(each run's particles x steps at the rate measured by the study's done runs, "
                  "else by the database's, else the stated 1.5e6 particle-steps/s; J runs at once) "
                  "above it refuses, exit code 2, nothing run. HH:MM:SS, D-HH:MM:SS or seconds; "
                  "0: none")
      ->capture_default_str();
  cmd->add_flag("--no-report", args->no_report,
                "Do not rewrite the study's report (default: <db folder>/<db name>-report/<study>)");
  cmd->callback([args, &outcome] { outcome.exit_code = run_command(*args); });
}

}  // namespace fracmap::cli
