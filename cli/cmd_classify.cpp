// `fracmap classify --study NAME [--db PATH] [--analysis SCENE] [--json]`:
// the done runs of a study classified again from what the database holds
// (their cracks and the final pore-pressure field, snapshot kind
// final_fluid), without re-simulating, with each run's own thresholds or a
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
#include "report/data.h"
#include "studies/scene_file.h"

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

// The thresholds a run was classified with: its scene JSON's analysis
// values (studies/scene_schema.cpp paths), the defaults where absent.
engine::ClassifyThresholds stored_thresholds(report::ReportData& data, const std::string& run_id) {
  engine::ClassifyThresholds t;
  struct Member {
    const char* name;
    double* value;
  };
  double cross_min = static_cast<double>(t.cross_min_cracks);
  double dilate_min = static_cast<double>(t.dilate_min_tensile);
  const Member members[] = {{"link_diameters", &t.link_diameters},
                            {"cross_diameters", &t.cross_diameters},
                            {"cross_fraction", &t.cross_fraction},
                            {"cross_min_cracks", &cross_min},
                            {"strand_separation_diameters", &t.strand_separation_diameters},
                            {"offset_diameters", &t.offset_diameters},
                            {"offset_fraction", &t.offset_fraction},
                            {"dilate_fraction", &t.dilate_fraction},
                            {"dilate_min_tensile", &dilate_min},
                            {"bin_diameters", &t.bin_diameters},
                            {"band_margin_diameters", &t.band_margin_diameters}};
  std::string sql = "SELECT ";
  for (std::size_t k = 0; k < std::size(members); ++k) {
    sql += fmt::format("{}json_extract(scene_json, '$.analysis.{}')", k ? ", " : "", members[k].name);
  }
  auto r = db::run_query(data.connection(),
                         sql + fmt::format(" FROM runs WHERE run_id = {}", report::sql_quote(run_id)));
  if (r.rows.empty()) return t;
  for (std::size_t k = 0; k < std::size(members); ++k) {
    *members[k].value = report::value_double(r.rows[0][k], *members[k].value);
  }
  t.cross_min_cracks = static_cast<std::size_t>(cross_min);
  t.dilate_min_tensile = static_cast<std::size_t>(dilate_min);
  return t;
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
    auto field = db::run_query(
        data.connection(),
        fmt::format("SELECT payload FROM snapshots WHERE run_id = {} AND kind = {} AND "
                    "encoding = 'binary' ORDER BY seq DESC LIMIT 1",
                    sql_quote(info.run_id), sql_quote(db::kSnapshotKindFinalFluid)));
    std::optional<db::StateSnapshot> end;
    if (!field.rows.empty()) {
      if (const auto* blob = std::get_if<db::Blob>(&field.rows[0][0])) end = db::decode_snapshot(blob->bytes);
    }
    std::vector<engine::Crack> cracks = data.cracks(info.run_id);
    for (const auto& o : outcomes.rows) {
      Row row;
      row.run_id = info.run_id;
      row.prefracture = value_int(o[0]);
      row.stored_cls = value_text(o[1]);
      row.stored_subtype = value_text(o[2]);
      const auto k = static_cast<std::size_t>(row.prefracture);
      const bool complete = end && end->extras.has_centre && k < info.scene.prefractures.size() &&
                            !std::holds_alternative<std::monostate>(o[3]) &&
                            !std::holds_alternative<std::monostate>(o[4]);
      if (complete) {
        engine::ClassifyInput in;
        in.cracks = cracks;
        in.borehole_x = end->extras.centre_x;
        in.borehole_y = end->extras.centre_y;
        in.borehole_radius = info.scene.borehole_radius;
        const report::PrefractureGeometry& g = info.scene.prefractures[k];
        in.prefracture.theta = g.theta;
        in.prefracture.distance = g.distance;
        in.prefracture.half_length = g.half_length;
        in.prefracture.thickness = g.thickness;
        in.prefracture.strength_ratio = g.alpha;
        in.prefracture.aperture_ratio = g.beta;
        in.sigma_H = info.scene.sigma_H;
        in.sigma_h = info.scene.sigma_h;
        in.particle_diameter = value_double(o[3]);
        in.injection_start = value_double(o[4]);
        for (const db::FluidDomain& d : end->extras.domains) {
          in.pressure.push_back({d.x, d.y, d.pressure, d.area});
        }
        row.now = engine::classify(in, given ? *given : stored_thresholds(data, info.run_id));
      }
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
                           "\"strands\":{},\"pressurised_fraction\":{},\"band_tensile\":{}}}",
                           engine::to_string(r.now->cls), json_or_null(sub), m.far_reach, m.tip_cracks,
                           m.strands, m.pressurised_fraction, m.band_tensile);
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
