// `fracmap expand FILE [--format table|json] [--db PATH]`: the run list of a
// study, one point per line with its axis values, seed and run id; with --db,
// the points numbered as that database numbers them (studies/cells.h: seeds
// added there join the list) and each run's status (pending when absent; a
// missing file means all pending and is not created). Runs nothing.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/reader.h"
#include "db/run_queries.h"
#include "studies/canonical.h"
#include "studies/cells.h"
#include "studies/study.h"

namespace fracmap::cli {

namespace {

// The value of axis `name` at p, or "-" (extra points set only some keys).
std::string value_of(const study::StudyPoint& p, const std::string& name) {
  for (const auto& v : p.values) {
    if (v.axis == name) return v.label;
  }
  return "-";
}

// Keys of an extra point that are not axes of the study.
std::string extra_keys(const study::Study& s, const study::StudyPoint& p) {
  std::string out;
  for (const auto& v : p.values) {
    if (std::find(s.axes.begin(), s.axes.end(), v.axis) != s.axes.end()) continue;
    const bool group = v.json.starts_with('{');
    out += fmt::format("{}{}={}{}{}", out.empty() ? "" : " ", v.axis, group ? "{" : "", v.label,
                       group ? "}" : "");
  }
  return out;
}

// status: one entry per point, or empty for no status column.
void print_table(const study::Study& s, std::span<const std::string> status) {
  std::vector<std::string> header{"#", "run_id", "seed"};
  for (const auto& a : s.axes) header.push_back(a);
  const bool any_extra =
      std::any_of(s.points.begin(), s.points.end(), [](const auto& p) { return p.extra; });
  if (any_extra) header.emplace_back("extra");
  if (!status.empty()) header.emplace_back("status");
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : s.points) {
    std::vector<std::string> row{p.extra ? fmt::format("{}+", p.index) : std::to_string(p.index),
                                 p.run_id, std::to_string(p.seed)};
    for (const auto& a : s.axes) row.push_back(value_of(p, a));
    if (any_extra) row.push_back(p.extra ? extra_keys(s, p) : "");
    if (!status.empty()) row.push_back(status[rows.size()]);
    rows.push_back(std::move(row));
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
  }
  auto print_row = [&](const std::vector<std::string>& r) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c) {
      line += c + 1 == r.size() ? r[c] : fmt::format("{:<{}}  ", r[c], width[c]);
    }
    fmt::print("{}\n", line);
  };
  print_row(header);
  for (const auto& r : rows) print_row(r);
}

void print_json(const study::Study& s, std::span<const std::string> status) {
  std::vector<std::string> axes;
  for (const auto& a : s.axes) axes.push_back(study::json_quote(a));
  fmt::print("{{\"study\":{},\"file\":{},\"kind\":\"{}\",\"fidelity\":{},\"model_version\":{},"
             "\"axes\":[{}],\"seeds\":[{}],\"points\":[\n",
             study::json_quote(s.name), study::json_quote(s.file),
             s.kind == study::InputKind::study ? "study" : "scene", study::json_quote(s.fidelity),
             study::json_quote(study::model_version()), fmt::join(axes, ","),
             fmt::join(s.seeds, ","));
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const study::StudyPoint& p = s.points[i];
    std::vector<std::string> values;
    for (const auto& v : p.values) values.push_back(study::json_quote(v.axis) + ":" + v.json);
    fmt::print("{{\"index\":{},\"run_id\":\"{}\",\"seed\":{},\"extra\":{},\"values\":{{{}}},{}"
               "\"scene\":{}}}{}\n",
               p.index, p.run_id, p.seed, p.extra ? "true" : "false", fmt::join(values, ","),
               status.empty() ? "" : "\"status\":" + study::json_quote(status[i]) + ",",
               p.canonical_json, i + 1 == s.points.size() ? "" : ",");
  }
  fmt::print("]}}\n");
}

// The database's numbering and one status per point, in list order
// (read-only; never creates the file).
std::vector<std::string> statuses(study::Study& s, const std::string& db_path) {
  std::error_code ec;
  if (!std::filesystem::exists(db_path, ec)) {
    return std::vector<std::string>(s.points.size(), std::string(db::to_string(db::RunStatus::pending)));
  }
  std::vector<std::string> out;
  with_db_errors([&] {
    db::Reader reader(db_path);
    study::number_study(s, reader, {});
    out.assign(s.points.size(), std::string(db::to_string(db::RunStatus::pending)));
    std::vector<std::string> ids;
    for (const auto& p : s.points) ids.push_back(p.run_id);
    const auto st = db::statuses_of(reader, ids);
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (st[i]) out[i] = std::string(db::to_string(*st[i]));
    }
  });
  return out;
}

}  // namespace

void add_expand(CLI::App& app, Outcome& outcome) {
  auto file = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("table");
  auto db_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("expand", "List the runs of a study: axis values, run ids");
  cmd->add_option("FILE", *file, "Study or scene file (TOML)")->required();
  cmd->add_option("--format", *format, "Output format")
      ->check(CLI::IsMember({"table", "json"}))
      ->capture_default_str();
  cmd->add_option("--db", *db_path,
                  "Database whose point numbers and run status to show (pending when absent)");
  cmd->callback([file, format, db_path, &outcome] {
    study::Study s = study::load_study(*file);
    // One status per point with --db; left empty, no column is printed.
    const std::vector<std::string> status =
        db_path->empty() ? std::vector<std::string>{} : statuses(s, *db_path);
    if (*format == "json") {
      print_json(s, status);
    } else {
      print_table(s, status);
    }
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
