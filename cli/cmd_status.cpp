// `fracmap status [--db PATH] [--json]`: runs per status, overall and per
// study; for each study its latest invocation (started, elapsed), an ETA while
// it runs, and the points running now. Reads one snapshot through a read-only
// connection, so it works while a study runs (docs/decisions/0030).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/export.h"
#include "db/query.h"
#include "db/reader.h"
#include "db/run_queries.h"
#include "db/scene_json.h"
#include "studies/canonical.h"
#include "studies/estimate.h"
#include "studies/runner_lock.h"
#include "studies/study.h"

namespace fracmap::cli {

namespace {

constexpr db::RunStatus kOrder[] = {db::RunStatus::done, db::RunStatus::running,
                                    db::RunStatus::pending, db::RunStatus::failed,
                                    db::RunStatus::interrupted};

std::int64_t total(const db::StatusCounts& c) {
  std::int64_t t = 0;
  for (std::int64_t n : c) t += n;
  return t;
}

double num(const db::Value& v, double fallback = 0.0) { return db::value_number(v, fallback); }
std::optional<double> opt_num(const db::Value& v) {
  if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
  return num(v);
}
std::string text(const db::Value& v) {
  const auto* s = std::get_if<std::string>(&v);
  return s ? *s : std::string();
}

// A run marked running: which point of which study, since when.
struct Running {
  std::string run_id, started_utc;
  std::int64_t point = 0, cell = 0, seed = 0;
  double running_s = 0.0;  // since started_utc
  int threads = 1;
};

struct StudyTiming {
  std::string started_utc;          // the latest `fracmap run` (or slurm submit) of the study
  std::optional<double> elapsed_s;  // since then: to now while it runs, else to its last run's end
  std::optional<double> eta_s;      // while it runs
  std::string eta_basis;            // how the ETA was made, or why there is none
  std::vector<Running> running;
};

struct Status {
  db::StatusReport counts;
  std::optional<bool> runner;  // a `fracmap run` holds the database
  std::map<std::string, StudyTiming> timing;
  std::int64_t schema = 0;  // the file's version
};

// Estimated particle-steps of each run of the study (studies/estimate.h),
// from the study text stored with it, expanded as the runner did (the
// fidelity its runs have). Seeds added with --seeds are not in the text:
// their cell's scene gives the estimate (the seed does not enter it).
std::map<std::string, double> run_estimates(db::Connection& db, const std::string& study,
                                            std::string& why_not) {
  const std::string lit = db::sql_literal(study);
  auto txt = db::run_query(db, "SELECT t.text FROM studies s JOIN study_texts t ON "
                               "t.text_id = s.text_id WHERE s.name = " + lit);
  auto fid = db::run_query(db, fmt::format("SELECT DISTINCT json_extract(r.scene_json, '{}') FROM "
                                           "points p JOIN runs r ON r.run_id = p.run_id WHERE p.study = {}",
                                           db::scene_json::kFidelity, lit));
  if (txt.rows.empty()) {
    why_not = "the study text is not stored";
    return {};
  }
  const std::string fidelity = fid.rows.size() == 1 ? text(fid.rows[0][0]) : std::string();
  study::Study s;
  try {
    s = study::load_study_text(text(txt.rows[0][0]), study, std::filesystem::current_path(), fidelity);
  } catch (const std::exception& e) {
    std::string first = e.what();
    why_not = "the stored study text does not load here: " + first.substr(0, first.find('\n'));
    return {};
  }
  // cell key (the scene without its seed) -> estimate, through SQLite's json_remove,
  // the function that made the stored cell keys.
  std::map<std::string, double> by_key;
  db::Statement key(db, fmt::format("SELECT json_remove(?1, '{}')", db::scene_json::kSeed));
  for (const study::StudyPoint& p : s.points) {
    key.bind(1, p.canonical_json);
    if (key.step()) by_key[key.column_text(0)] = study::estimated_particle_steps(p.scene);
    key.reset();
  }
  std::map<std::string, double> out;
  auto rows = db::run_query(db, "SELECT p.run_id, c.cell_key FROM points p JOIN cells c ON "
                                "c.study = p.study AND c.cell = p.cell WHERE p.study = " + lit);
  for (const auto& r : rows.rows) {
    auto it = by_key.find(text(r[1]));
    if (it != by_key.end()) out[text(r[0])] = it->second;
  }
  if (out.empty()) why_not = "the stored study text gives none of its runs' scenes";
  return out;
}

Status read_status(const std::string& path, db::Reader& reader) {
  Status st;
  st.runner = study::runner_holds(path);
  db::Connection& db = reader.connection();
  st.counts = reader.status();  // its own read transaction
  // Points gained their cells in schema 6; an older file (read, never
  // upgraded, by status) gets its counts alone.
  st.schema = db.query_int("PRAGMA user_version");
  if (st.schema < 6) return st;
  db.exec("BEGIN");  // one snapshot for the rest
  try {
    // Running points: the run's study is the one it runs under (runs.study).
    auto run = db::run_query(
        db, fmt::format("SELECT r.study, min(p.idx), p.cell, CAST(json_extract(r.scene_json, '{}') "
            "AS INTEGER), r.run_id, r.started_utc, (julianday('now') - julianday(r.started_utc)) * 86400.0, "
            "COALESCE(r.threads, 1) FROM runs r JOIN points p ON p.run_id = r.run_id AND p.study = r.study "
            "WHERE r.status = 'running' GROUP BY r.run_id ORDER BY r.study, min(p.idx)", db::scene_json::kSeed));
    for (const auto& r : run.rows) {
      Running x;
      x.point = static_cast<std::int64_t>(num(r[1]));
      x.cell = static_cast<std::int64_t>(num(r[2]));
      x.seed = static_cast<std::int64_t>(num(r[3]));
      x.run_id = text(r[4]);
      x.started_utc = text(r[5]);
      x.running_s = std::max(num(r[6]), 0.0);
      x.threads = static_cast<int>(num(r[7], 1));
      st.timing[text(r[0])].running.push_back(x);
    }
    const auto costs = db::measured_costs(reader);
    for (const db::StudyProgress& sp : st.counts.studies) {
      StudyTiming& t = st.timing[sp.study];
      const std::string lit = db::sql_literal(sp.study);
      auto when = db::run_query(
          db, "SELECT s.updated_utc, (julianday('now') - julianday(s.updated_utc)) * 86400.0, "
              "(SELECT (julianday(max(r.finished_utc)) - julianday(s.updated_utc)) * 86400.0 FROM runs r "
              " WHERE r.study = s.name AND r.finished_utc >= s.updated_utc) "
              "FROM studies s WHERE s.name = " + lit);
      if (when.rows.empty()) continue;
      t.started_utc = text(when.rows[0][0]);
      t.elapsed_s = t.running.empty() ? opt_num(when.rows[0][2]) : opt_num(when.rows[0][1]);
      if (t.running.empty()) continue;
      // ETA as the runner makes it (studies/runner.cpp): the runs left at the
      // study's measured seconds per estimated particle-step, over the lanes
      // running now.
      const std::map<std::string, double> est = run_estimates(db, sp.study, t.eta_basis);
      if (est.empty()) continue;
      const study::Rate rate = study::particle_step_rate(costs, t.running.front().threads, est);
      double mean = 0.0;
      for (const auto& [id, e] : est) mean += e / static_cast<double>(est.size());
      // Left: what the invocation runs and has not finished. It takes every
      // run not done when it starts, so a run that failed or was interrupted
      // before it (stale `running` rows are marked interrupted before the
      // study is registered) is still to run; one that ended since is not.
      auto left = db::run_query(
          db, "SELECT DISTINCT p.run_id FROM points p JOIN runs r ON r.run_id = p.run_id "
              "JOIN studies s ON s.name = p.study WHERE p.study = " + lit +
              " AND (r.status IN ('pending', 'running') OR (r.status IN ('failed', 'interrupted') "
              "AND (r.finished_utc IS NULL OR r.finished_utc < s.updated_utc)))");
      std::map<std::string, double> running_for;
      for (const Running& x : t.running) running_for[x.run_id] = x.running_s;
      double remaining = 0.0;
      std::size_t guessed = 0;
      for (const auto& r : left.rows) {
        auto it = est.find(text(r[0]));
        if (it == est.end()) ++guessed;
        double wall = (it == est.end() ? mean : it->second) * rate.seconds_per_particle_step;
        auto rf = running_for.find(text(r[0]));
        if (rf != running_for.end()) wall = std::max(wall - rf->second, 0.0);
        remaining += wall;
      }
      t.eta_s = remaining / static_cast<double>(t.running.size());
      t.eta_basis = fmt::format(
          "{} run(s) left, {} running now; {}", left.rows.size(), t.running.size(),
          rate.measured_runs == 0 ? std::string("no run measured yet: the default rate")
          : rate.per_estimate ? fmt::format("rate from {} of the study's done run(s)", rate.measured_runs)
                              : fmt::format("rate from {} done run(s) of other studies", rate.measured_runs));
      if (guessed > 0) t.eta_basis += fmt::format("; {} run(s) at the mean estimate", guessed);
    }
  } catch (...) {
    db.exec("COMMIT");
    throw;
  }
  db.exec("COMMIT");
  return st;
}

std::string opt_duration(const std::optional<double>& s) { return s ? duration_text(*s) : "--"; }

void print_status(const Status& st) {
  const db::StatusReport& r = st.counts;
  std::string line = fmt::format("runs: {}", total(r.runs));
  for (db::RunStatus s : kOrder) {
    line += fmt::format("  {} {}", db::to_string(s), r.runs[static_cast<std::size_t>(s)]);
  }
  fmt::print("{}\n", line);
  if (st.schema < 6) {
    fmt::print("schema version {}: elapsed, ETA and the running points need version 6 or later "
               "(`fracmap run` upgrades the file)\n",
               st.schema);
  }
  const std::int64_t running = r.runs[static_cast<std::size_t>(db::RunStatus::running)];
  if (running > 0 && st.runner && !*st.runner) {
    fmt::print("no `fracmap run` holds the database: its {} running run(s) were left by a runner that "
               "stopped; the next `fracmap run` marks them interrupted\n",
               running);
  }
  if (r.studies.empty()) return;
  std::size_t w = 5;
  for (const auto& s : r.studies) w = std::max(w, s.study.size());
  std::string header = fmt::format("{:<{}}  {:>6}", "study", w, "points");
  for (db::RunStatus s : kOrder) header += fmt::format("  {:>11}", db::to_string(s));
  header += fmt::format("  {:>8}  {:>8}", "elapsed", "ETA");
  fmt::print("{}\n", header);
  for (const auto& s : r.studies) {
    std::string row = fmt::format("{:<{}}  {:>6}", s.study, w, s.points);
    for (db::RunStatus st2 : kOrder) {
      row += fmt::format("  {:>11}", s.counts[static_cast<std::size_t>(st2)]);
    }
    auto it = st.timing.find(s.study);
    const StudyTiming empty;
    const StudyTiming& t = it == st.timing.end() ? empty : it->second;
    row += fmt::format("  {:>8}  {:>8}", opt_duration(t.elapsed_s), opt_duration(t.eta_s));
    fmt::print("{}\n", row);
  }
  for (const auto& [study, t] : st.timing) {
    if (t.running.empty()) continue;
    fmt::print("{}: started {}; ETA {} ({})\n", study, t.started_utc, opt_duration(t.eta_s), t.eta_basis);
    for (const Running& x : t.running) {
      fmt::print("  running: point {} (cell {}, seed {}) run {} for {}\n", x.point, x.cell, x.seed,
                 x.run_id, duration_text(x.running_s));
    }
  }
}

std::string json_num(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? study::format_double(*v) : "null";
}

void print_json(const Status& st) {
  auto counts = [](const db::StatusCounts& c) {
    std::string s = fmt::format("{{\"total\":{}", total(c));
    for (db::RunStatus k : kOrder) s += fmt::format(",\"{}\":{}", db::to_string(k), c[static_cast<std::size_t>(k)]);
    return s + "}";
  };
  std::string out = "{\"runs\":" + counts(st.counts.runs) + ",\"runner_active\":" +
                    (st.runner ? (*st.runner ? "true" : "false") : "null") + ",\"studies\":[";
  bool first = true;
  for (const auto& s : st.counts.studies) {
    auto it = st.timing.find(s.study);
    const StudyTiming empty;
    const StudyTiming& t = it == st.timing.end() ? empty : it->second;
    out += first ? "" : ",";
    first = false;
    out += fmt::format("{{\"study\":{},\"points\":{},\"runs\":{},\"started_utc\":{},\"elapsed_s\":{},"
                       "\"eta_s\":{},\"eta_basis\":{},\"running\":[",
                       study::json_quote(s.study), s.points, counts(s.counts),
                       t.started_utc.empty() ? "null" : study::json_quote(t.started_utc),
                       json_num(t.elapsed_s), json_num(t.eta_s),
                       t.eta_basis.empty() ? "null" : study::json_quote(t.eta_basis));
    for (std::size_t i = 0; i < t.running.size(); ++i) {
      const Running& x = t.running[i];
      out += fmt::format("{}{{\"point\":{},\"cell\":{},\"seed\":{},\"run_id\":{},\"started_utc\":{},"
                         "\"running_s\":{}}}",
                         i ? "," : "", x.point, x.cell, x.seed, study::json_quote(x.run_id),
                         study::json_quote(x.started_utc), json_num(x.running_s));
    }
    out += "]}";
  }
  fmt::print("{}]}}\n", out);
}

}  // namespace

void add_status(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "status", "Count runs by status, overall and per study, with each study's elapsed time, "
                "ETA and the points running now");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_flag("--json", args->json,
                "One JSON object: runs (counts), runner_active, studies (points, runs, started_utc, "
                "elapsed_s, eta_s, eta_basis, running: point, cell, seed, run_id, started_utc, running_s)");
  cmd->callback([args, &outcome] {
    with_db_errors([&] {
      db::Reader reader(args->db);
      if (reader.immutable()) note_immutable(args->db);
      const Status st = read_status(args->db, reader);
      if (args->json) {
        print_json(st);
      } else {
        print_status(st);
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
