// `fracmap classify --study NAME [--db PATH] [--analysis SCENE] [--json]`:
// the done runs of a study classified again from what the database holds
// (their cracks, the final pore-pressure field, snapshot kind final_fluid,
// and the most pressurised fields during the run, kind peak_fluid),
// without re-simulating, with each run's own thresholds or a
// scene file's; prints the stored class beside the new one. Read-only: the
// stored outcomes do not change.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/snapshot_payload.h"
#include "engine/classify.h"
#include "engine/simulation.h"
#include "report/data.h"
#include "studies/scene_file.h"
#include "studies/scene_schema.h"

namespace fracmap::cli {

namespace {

struct Args {
  std::string db = "fracmap.db";
  std::string study;
  std::string analysis;
  bool json = false;
};

struct Row {
  std::string run_id;
  std::int64_t prefracture = 0;
  std::string stored_cls, stored_subtype;
  std::optional<engine::PrefractureOutcome> now;  // nullopt: the run has no stored field
};

std::string json_or_null(const std::string& s) { return s.empty() ? "null" : "\"" + s + "\""; }

// The scene a run was stored with, read back from its canonical JSON
// through the scene schema (the inverse of studies/canonical.cpp). Array
// fields keep their defaults: classification reads none of them.
engine::Scene stored_scene(report::ReportData& data, const std::string& run_id) {
  const std::string from = fmt::format(" FROM runs WHERE run_id = {}", report::sql_quote(run_id));
  auto value_at = [&](const std::string& path) {
    auto r = db::run_query(data.connection(),
                           fmt::format("SELECT json_extract(scene_json, {})", report::sql_quote(path)) + from);
    return r.rows.empty() ? db::Value{} : r.rows[0][0];
  };
  engine::Scene scene;
  auto n = db::run_query(data.connection(),
                         "SELECT json_array_length(scene_json, '$.prefractures')" + from);
  if (!n.rows.empty()) scene.prefractures.resize(static_cast<std::size_t>(report::value_int(n.rows[0][0])));
  for (const study::FieldSpec& f : study::scene_fields()) {
    if (!f.identity || f.kind == study::ValueKind::number_array) continue;
    const bool per_pf = f.scope == study::FieldScope::prefracture;
    for (std::size_t i = 0; i < (per_pf ? scene.prefractures.size() : 1); ++i) {
      db::Value v = value_at(per_pf ? fmt::format("$.prefractures[{}].{}", i, f.engine_path)
                                    : fmt::format("$.{}", f.engine_path));
      if (std::holds_alternative<std::monostate>(v)) continue;  // absent: the default stays
      switch (f.kind) {
        case study::ValueKind::number: f.set(scene, i, report::value_double(v)); break;
        case study::ValueKind::integer: f.set(scene, i, report::value_int(v)); break;
        case study::ValueKind::boolean: f.set(scene, i, report::value_int(v) != 0); break;
        case study::ValueKind::string:
        case study::ValueKind::enumeration: f.set(scene, i, report::value_text(v)); break;
        case study::ValueKind::number_array: break;
      }
    }
  }
  return scene;
}

std::vector<Row> reclassify(report::ReportData& data, const std::string& study,
                            const std::optional<engine::ClassifyThresholds>& given) {
  using report::sql_quote;
  using report::value_double;
  using report::value_int;
  using report::value_text;
  std::vector<Row> rows;
  for (const report::RunInfo& info : data.runs(study)) {
    if (info.status != "done") continue;
    auto outcomes = db::run_query(
        data.connection(),
        fmt::format("SELECT prefracture, class, subtype, "
                    "json_extract(metrics_json, '$.particle_diameter_m'), "
                    "json_extract(metrics_json, '$.injection_start_s') FROM outcomes "
                    "WHERE run_id = {} ORDER BY prefracture",
                    sql_quote(info.run_id)));
    if (outcomes.rows.empty()) continue;
    // The final field (the last one stored) and the fields during the run.
    auto fields = db::run_query(
        data.connection(),
        fmt::format("SELECT kind, time_s, payload FROM snapshots WHERE run_id = {} AND kind IN ({}, {}) "
                    "AND encoding = 'binary' ORDER BY seq",
                    sql_quote(info.run_id), sql_quote(db::kSnapshotKindFinalFluid),
                    sql_quote(db::kSnapshotKindPeakFluid)));
    std::optional<db::StateSnapshot> end;
    double end_time = 0.0;
    std::vector<engine::PressureField> during;
    for (const auto& f : fields.rows) {
      const auto* blob = std::get_if<db::Blob>(&f[2]);
      if (!blob) continue;
      db::StateSnapshot snap = db::decode_snapshot(blob->bytes);
      if (value_text(f[0]) == db::kSnapshotKindFinalFluid) {
        end = std::move(snap);
        end_time = value_double(f[1]);
        continue;
      }
      engine::PressureField pf;
      pf.time = value_double(f[1]);
      for (const db::FluidDomain& d : snap.extras.domains) pf.samples.push_back({d.x, d.y, d.pressure, d.area});
      during.push_back(std::move(pf));
    }
    const auto& first = outcomes.rows[0];
    const bool complete = end && end->extras.has_centre &&
                          !std::holds_alternative<std::monostate>(first[3]) &&
                          !std::holds_alternative<std::monostate>(first[4]);
    std::vector<engine::PrefractureOutcome> now;
    if (complete) {
      // The fields engine::classify_run reads, as the run left them.
      engine::Scene scene = stored_scene(data, info.run_id);
      if (given) scene.analysis.classify = *given;
      engine::SimulationResult r;
      r.cracks = data.cracks(info.run_id);
      r.particle_diameter = value_double(first[3]);
      r.injection_start = value_double(first[4]);
      for (const db::FluidDomain& d : end->extras.domains) {
        r.final_pressure.push_back({d.x, d.y, d.pressure, d.area});
      }
      r.final_pressure_time = end_time;
      r.peak_pressure = std::move(during);
      now = engine::classify_run(scene, r, end->extras.centre_x, end->extras.centre_y);
    }
    for (const auto& o : outcomes.rows) {
      Row row;
      row.run_id = info.run_id;
      row.prefracture = value_int(o[0]);
      row.stored_cls = value_text(o[1]);
      row.stored_subtype = value_text(o[2]);
      const auto k = static_cast<std::size_t>(row.prefracture);
      if (k < now.size()) row.now = now[k];
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

void print(const std::vector<Row>& rows, bool json) {
  if (json) {
    std::string out = "[";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      if (i > 0) out += ',';
      out += fmt::format("{{\"run_id\":\"{}\",\"prefracture\":{},\"stored_class\":{},"
                         "\"stored_subtype\":{}",
                         r.run_id, r.prefracture, json_or_null(r.stored_cls), json_or_null(r.stored_subtype));
      if (r.now) {
        const engine::PrefractureMetrics& m = r.now->metrics;
        std::string sub = r.now->subtype == engine::CrossSubtype::none
                              ? ""
                              : std::string(engine::to_string(r.now->subtype));
        out += fmt::format(",\"class\":\"{}\",\"subtype\":{},\"far_reach_m\":{},\"tip_cracks\":{},"
                           "\"strands\":{},\"pressurised_fraction\":{},\"pressurised_time_s\":{},"
                           "\"band_tensile\":{}}}",
                           engine::to_string(r.now->cls), json_or_null(sub), m.far_reach, m.tip_cracks,
                           m.strands, m.pressurised_fraction,
                           m.pressurised_time ? fmt::format("{}", *m.pressurised_time) : "null",
                           m.band_tensile);
      } else {
        out += ",\"class\":null}";
      }
    }
    fmt::print("{}]\n", out);
    return;
  }
  fmt::print("{:<18} {:>3}  {:<19} {:<19} {:>11} {:>6}\n", "run", "pf", "stored", "now",
             "pressurised", "reach");
  std::size_t changed = 0, missing = 0;
  for (const Row& r : rows) {
    std::string stored = r.stored_cls + (r.stored_subtype.empty() ? "" : "/" + r.stored_subtype);
    if (!r.now) {
      ++missing;
      fmt::print("{:<18} {:>3}  {:<19} {:<19}\n", r.run_id, r.prefracture, stored,
                 "(no stored field)");
      continue;
    }
    std::string now(engine::to_string(r.now->cls));
    if (r.now->subtype != engine::CrossSubtype::none) now += "/" + std::string(engine::to_string(r.now->subtype));
    if (now != stored) ++changed;
    fmt::print("{:<18} {:>3}  {:<19} {:<19} {:>11.2f} {:>4.1f}mm\n", r.run_id, r.prefracture,
               stored, now, r.now->metrics.pressurised_fraction, r.now->metrics.far_reach * 1e3);
  }
  fmt::print("{} outcomes, {} changed, {} without a stored field (run before fracmap-model-4)\n",
             rows.size(), changed, missing);
}

}  // namespace

void add_classify(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "classify",
      "Classify a study's stored runs again (other thresholds, a newer rule) without re-simulating");
  cmd->add_option("--db", args->db, "Database file (opened read-only)")->capture_default_str();
  cmd->add_option("--study", args->study, "Study whose done runs to classify")->required();
  cmd->add_option("--analysis", args->analysis,
                  "Scene file (e.g. preset = \"zhou2008-lab\" and an [analysis] table) whose "
                  "analysis settings are used; default: each run's own");
  cmd->add_flag("--json", args->json, "Print one JSON array");
  cmd->callback([args, &outcome] {
    std::optional<engine::ClassifyThresholds> thresholds;
    if (!args->analysis.empty()) thresholds = study::load_scene_file(args->analysis).analysis.classify;
    with_db_errors([&] {
      report::ReportData data(args->db);
      std::vector<std::string> studies = data.studies();
      if (std::find(studies.begin(), studies.end(), args->study) == studies.end()) {
        throw UsageError(fmt::format("no study '{}' in {}", args->study, args->db));
      }
      print(reclassify(data, args->study, thresholds), args->json);
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
