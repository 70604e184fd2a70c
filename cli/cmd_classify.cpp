// `fracmap classify --study NAME [--db PATH] [--analysis SCENE] [--json]`:
// the done runs of a study classified again from what the database holds
// (their cracks, each pre-fracture's band trace, snapshot kind band_trace;
// for runs before model 7 the band from the stored pore fields, kinds
// final_fluid and peak_fluid), without re-simulating, with the current
// rules (docs/decisions/0016) and each run's own thresholds or a scene
// file's; prints the stored class and the rules that made it beside the
// new one. Read-only: the stored outcomes do not change.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/band_trace.h"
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
  std::string stored_rules;  // the rules that made the stored class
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
                    "json_extract(metrics_json, '$.injection_start_s'), "
                    "json_extract(metrics_json, '$.rules') FROM outcomes "
                    "WHERE run_id = {} ORDER BY prefracture",
                    sql_quote(info.run_id)));
    if (outcomes.rows.empty()) continue;
    const auto& first = outcomes.rows[0];
    const bool has_frame = !std::holds_alternative<std::monostate>(first[3]) &&
                           !std::holds_alternative<std::monostate>(first[4]);
    // The borehole centre, from the final field's snapshot.
    auto fields = db::run_query(
        data.connection(),
        fmt::format("SELECT kind, time_s, payload FROM snapshots WHERE run_id = {} AND kind IN ({}, {}) "
                    "AND encoding = 'binary' ORDER BY seq",
                    sql_quote(info.run_id), sql_quote(db::kSnapshotKindFinalFluid),
                    sql_quote(db::kSnapshotKindPeakFluid)));
    std::optional<db::StateSnapshot> end;
    std::vector<engine::PressureField> stored_fields;  // runs before the band trace
    for (const auto& f : fields.rows) {
      const auto* blob = std::get_if<db::Blob>(&f[2]);
      if (!blob) continue;
      db::StateSnapshot snap = db::decode_snapshot(blob->bytes);
      engine::PressureField pf;
      pf.time = value_double(f[1]);
      for (const db::FluidDomain& d : snap.extras.domains) pf.samples.push_back({d.x, d.y, d.pressure, d.area, 0.0});
      stored_fields.push_back(std::move(pf));
      if (value_text(f[0]) == db::kSnapshotKindFinalFluid) end = std::move(snap);
    }
    const bool complete = end && end->extras.has_centre && has_frame;
    std::vector<engine::PrefractureOutcome> now;
    if (complete) {
      // The fields engine::classify_run reads, as the run left them.
      engine::Scene scene = stored_scene(data, info.run_id);
      const engine::ClassifyThresholds own = scene.analysis.classify;
      if (given) scene.analysis.classify = *given;
      const bool other_bins = given && (given->bin_diameters != own.bin_diameters ||
                                        given->band_margin_diameters != own.band_margin_diameters);
      engine::SimulationResult r;
      r.cracks = data.cracks(info.run_id);
      r.particle_diameter = value_double(first[3]);
      r.injection_start = value_double(first[4]);
      const double bx = end->extras.centre_x, by = end->extras.centre_y;
      for (std::size_t k = 0; k < scene.prefractures.size(); ++k) {
        std::vector<engine::BandSample> trace = db::read_band_trace(data.connection(), info.run_id, k);
        const bool rebinned = trace.empty() || other_bins;
        if (rebinned) {
          // Before model 7 (or with other bins): the band from the stored
          // pore fields, the injected volume and borehole pressure from the
          // time series at their times.
          trace.clear();
          std::vector<engine::PressureField> by_time = stored_fields;
          std::stable_sort(by_time.begin(), by_time.end(),
                           [](const auto& a, const auto& b) { return a.time < b.time; });
          for (const engine::PressureField& f : by_time) {
            if (!trace.empty() && trace.back().time == f.time) continue;
            engine::BandSample b = engine::band_sample(f.samples, scene.prefractures[k], bx, by,
                                                       r.particle_diameter, scene.analysis.classify);
            b.fluid.clear();
            b.time = f.time;
            auto ts = db::run_query(
                data.connection(),
                fmt::format("SELECT injected_volume_m3, injection_pressure_Pa FROM timeseries WHERE "
                            "run_id = {} ORDER BY abs(t_s - {}) LIMIT 1",
                            sql_quote(info.run_id), f.time));
            if (!ts.rows.empty()) {
              b.injected_volume = value_double(ts.rows[0][0]);
              b.borehole_pressure = value_double(ts.rows[0][1]);
            }
            trace.push_back(std::move(b));
          }
        }
        r.band_trace.push_back(std::move(trace));
      }
      now = engine::classify_run(scene, r, bx, by);
    }
    for (const auto& o : outcomes.rows) {
      Row row;
      row.run_id = info.run_id;
      row.prefracture = value_int(o[0]);
      row.stored_cls = value_text(o[1]);
      row.stored_subtype = value_text(o[2]);
      // Outcomes before model 7 carry no rules: fracmap-classify-1 (0008).
      row.stored_rules = std::holds_alternative<std::monostate>(o[5]) ? "fracmap-classify-1" : value_text(o[5]);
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
                         "\"stored_subtype\":{},\"stored_rules\":\"{}\",\"rules\":\"{}\"",
                         r.run_id, r.prefracture, json_or_null(r.stored_cls), json_or_null(r.stored_subtype),
                         r.stored_rules, engine::kClassifyRules);
      if (r.now) {
        const engine::PrefractureMetrics& m = r.now->metrics;
        std::string sub = r.now->subtype == engine::CrossSubtype::none
                              ? ""
                              : std::string(engine::to_string(r.now->subtype));
        auto opt = [](const std::optional<double>& v) { return v ? fmt::format("{}", *v) : std::string("null"); };
        out += fmt::format(",\"class\":\"{}\",\"subtype\":{},\"far_reach_m\":{},\"tip_cracks\":{},"
                           "\"strands\":{},\"pressurised_fraction\":{},\"pressurised_time_s\":{},"
                           "\"band_tensile\":{},\"band_shear\":{},\"reach_time_s\":{},"
                           "\"dilation_time_s\":{},\"breakout_time_s\":{},\"arrest_time_s\":{},"
                           "\"crossed_later\":{},\"front_plus_m\":{},\"front_minus_m\":{},"
                           "\"away_pressure_Pa\":{},\"front_needed_m\":{},"
                           "\"band_reading\":\"{}\",\"band_slip_m\":{},\"band_opening_m\":{},"
                           "\"zone_lo_along_m\":{},\"zone_hi_along_m\":{}}}",
                           engine::to_string(r.now->cls), json_or_null(sub), m.far_reach, m.tip_cracks,
                           m.strands, m.pressurised_fraction, opt(m.pressurised_time), m.band_tensile,
                           m.band_shear, opt(m.time_reached), opt(m.dilation_time), opt(m.breakout_time),
                           opt(m.arrest_time), m.crossed_later ? "true" : "false", m.front_plus,
                           m.front_minus, m.away_pressure, m.front_needed,
                           m.read_per_pore ? "pore" : "bin_mean", opt(m.slip), opt(m.band_opening),
                           opt(m.zone_lo_along), opt(m.zone_hi_along));
      } else {
        out += ",\"class\":null}";
      }
    }
    fmt::print("{}]\n", out);
    return;
  }
  fmt::print("rules now: {}\n", engine::kClassifyRules);
  fmt::print("{:<18} {:>3}  {:<19} {:<19} {:<19} {:>11} {:>6}\n", "run", "pf", "stored", "stored rules",
             "now", "pressurised", "reach");
  std::size_t changed = 0, missing = 0, by_mean = 0;
  for (const Row& r : rows) {
    std::string stored = r.stored_cls + (r.stored_subtype.empty() ? "" : "/" + r.stored_subtype);
    if (!r.now) {
      ++missing;
      fmt::print("{:<18} {:>3}  {:<19} {:<19} {:<19}\n", r.run_id, r.prefracture, stored,
                 r.stored_rules, "(no stored field)");
      continue;
    }
    std::string now(engine::to_string(r.now->cls));
    if (r.now->subtype != engine::CrossSubtype::none) now += "/" + std::string(engine::to_string(r.now->subtype));
    if (now != stored) ++changed;  // before the crossed-later note
    if (!r.now->metrics.read_per_pore) ++by_mean;
    if (r.now->metrics.crossed_later) now += " (crossed later)";
    fmt::print("{:<18} {:>3}  {:<19} {:<19} {:<19} {:>11.2f} {:>4.1f}mm\n", r.run_id, r.prefracture,
               stored, r.stored_rules, now, r.now->metrics.pressurised_fraction,
               r.now->metrics.far_reach * 1e3);
  }
  fmt::print("{} outcomes, {} changed, {} without a stored field (run before fracmap-model-4)\n",
             rows.size(), changed, missing);
  if (by_mean > 0) {
    fmt::print("{} outcomes read the band's bin means, not its pores: their band traces predate "
               "{} (model 7 or older); run them again for the per-pore reading\n",
               by_mean, engine::kClassifyRules);
  }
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
