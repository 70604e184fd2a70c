#include "report/data.h"

#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "db/crack_rows.h"

namespace fracmap::report {

std::string sql_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

double value_double(const db::Value& v, double fallback) { return db::value_number(v, fallback); }

std::int64_t value_int(const db::Value& v, std::int64_t fallback) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return static_cast<std::int64_t>(std::llround(*d));
  return fallback;
}

std::string value_text(const db::Value& v) {
  struct Visitor {
    std::string operator()(std::monostate) const { return {}; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const db::Blob& b) const {
      return fmt::format("({} bytes)", b.bytes.size());
    }
  };
  return std::visit(Visitor{}, v);
}

ReportData::ReportData(const std::string& db_path) : db_(db::open_guarded(db_path)) {}

std::vector<std::string> ReportData::studies() {
  auto r = db::run_query(db_, "SELECT name FROM studies ORDER BY name");
  std::vector<std::string> out;
  for (const auto& row : r.rows) out.push_back(value_text(row[0]));
  return out;
}

std::vector<MapRow> ReportData::map(const std::string& study) {
  auto r = db::run_query(
      db_, fmt::format("SELECT point, theta_deg, sigma_Hmax_MPa, sigma_hmin_MPa, dsigma_MPa, alpha, "
                       "beta, seed, fidelity, prefracture, class, subtype, status, run_id, "
                       "(SELECT json_extract(o.metrics_json, '$.crossed_later') FROM outcomes o "
                       "WHERE o.run_id = m.run_id AND o.prefracture = m.prefracture), cell "
                       "FROM interaction_map m WHERE study = {} ORDER BY point, prefracture",
                       sql_quote(study)));
  auto ax = db::run_query(db_, fmt::format("SELECT point, axis, value FROM point_axes WHERE "
                                           "study = {} ORDER BY point",
                                           sql_quote(study)));
  std::map<std::int64_t, std::vector<std::pair<std::string, std::string>>> axes;
  for (const auto& v : ax.rows) axes[value_int(v[0])].emplace_back(value_text(v[1]), value_text(v[2]));
  std::vector<MapRow> out;
  for (const auto& v : r.rows) {
    MapRow m;
    m.point = value_int(v[0]);
    m.theta_deg = value_double(v[1]);
    m.sigma_H_MPa = value_double(v[2]);
    m.sigma_h_MPa = value_double(v[3]);
    m.dsigma_MPa = value_double(v[4]);
    m.alpha = value_double(v[5]);
    m.beta = value_double(v[6]);
    m.seed = value_int(v[7]);
    m.fidelity = value_text(v[8]);
    m.prefracture = value_int(v[9]);
    m.cls = value_text(v[10]);
    m.subtype = value_text(v[11]);
    m.status = value_text(v[12]);
    m.run_id = value_text(v[13]);
    m.crossed_later = std::holds_alternative<std::int64_t>(v[14]) && value_int(v[14]) != 0;
    m.cell = value_int(v[15]);
    if (auto it = axes.find(m.point); it != axes.end()) m.axes = it->second;
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<RunInfo> ReportData::runs(const std::string& study) {
  constexpr const char* kCols =
      "r.run_id, r.status, r.reason, r.attempts, r.study, r.wall_s, r.simulated_time_s, r.steps, "
      "r.particles, r.model_version, r.git_commit, r.compiler, "
      "(SELECT group_concat(j.key || ' ' || j.value, ', ') FROM json_each(r.libraries_json) j) AS libraries, "
      "r.host, "
      "r.threads, r.peak_memory_bytes, r.created_utc, r.started_utc, r.finished_utc";
  auto r = db::run_query(
      db_, fmt::format(
               "SELECT {}, "
               "json_extract(r.scene_json, '$.material.friction'), "
               "json_extract(r.scene_json, '$.material.bond_tensile_mean'), "
               "json_extract(r.scene_json, '$.material.bond_shear_mean'), "
               "json_extract(r.scene_json, '$.material.contact_modulus'), "
               "json_extract(r.scene_json, '$.borehole_radius'), "
               "json_extract(r.scene_json, '$.specimen.width'), "
               "json_extract(r.scene_json, '$.specimen.height'), "
               "json_extract(r.scene_json, '$.sigma_H'), json_extract(r.scene_json, '$.sigma_h'), "
               "json_array_length(r.scene_json, '$.prefractures'), "
               "json_extract(r.scene_json, '$.numerics.time_scale'), "
               "(SELECT group_concat(j.value, ', ') FROM json_each(r.scene_json, '$.outputs.snapshot_times') j) "
               "FROM runs r JOIN (SELECT run_id, min(idx) AS first FROM points WHERE study = {} "
               "GROUP BY run_id) p ON p.run_id = r.run_id ORDER BY p.first",
               kCols, sql_quote(study)));
  const std::size_t nprov = 19;
  std::vector<RunInfo> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& v : r.rows) {
    RunInfo info;
    info.run_id = value_text(v[0]);
    info.status = value_text(v[1]);
    info.reason = value_text(v[2]);
    for (std::size_t i = 0; i < nprov; ++i) {
      info.provenance_columns.push_back(r.columns[i]);
      info.provenance.push_back(value_text(v[i]));
    }
    SceneParams& s = info.scene;
    s.friction = value_double(v[nprov], 0.5);
    s.bond_tensile_mean = value_double(v[nprov + 1], nan);
    s.bond_shear_mean = value_double(v[nprov + 2], nan);
    s.contact_modulus = value_double(v[nprov + 3], nan);
    s.borehole_radius = value_double(v[nprov + 4], 0.0);
    s.width = value_double(v[nprov + 5], nan);
    s.height = value_double(v[nprov + 6], nan);
    s.sigma_H = value_double(v[nprov + 7], nan);
    s.sigma_h = value_double(v[nprov + 8], nan);
    s.time_scale = value_double(v[nprov + 10], 1.0);
    s.snapshot_times = value_text(v[nprov + 11]);
    std::int64_t npf = value_int(v[nprov + 9], 0);
    for (std::int64_t k = 0; k < npf; ++k) {
      auto pf = db::run_query(
          db_, fmt::format("SELECT json_extract(scene_json, '$.prefractures[{0}].theta'), "
                           "json_extract(scene_json, '$.prefractures[{0}].distance'), "
                           "json_extract(scene_json, '$.prefractures[{0}].half_length'), "
                           "json_extract(scene_json, '$.prefractures[{0}].thickness'), "
                           "json_extract(scene_json, '$.prefractures[{0}].strength_ratio'), "
                           "json_extract(scene_json, '$.prefractures[{0}].aperture_ratio') "
                           "FROM runs WHERE run_id = {1}",
                           k, sql_quote(info.run_id)));
      if (pf.rows.empty()) break;
      const auto& p = pf.rows[0];
      s.prefractures.push_back({value_double(p[0]), value_double(p[1], 0.04),
                                value_double(p[2], 0.04), value_double(p[3], 0.005),
                                value_double(p[4], 1.0), value_double(p[5], 1.0)});
    }
    out.push_back(std::move(info));
  }
  return out;
}

std::vector<engine::Crack> ReportData::cracks(const std::string& run_id) {
  return db::read_cracks(db_, run_id);
}

std::vector<db::StateSnapshot> ReportData::state_snapshots(const std::string& run_id) {
  auto r = db::run_query(
      db_, fmt::format("SELECT payload FROM snapshots WHERE run_id = {} AND kind = {} AND "
                       "encoding = 'binary' ORDER BY time_s, seq",
                       sql_quote(run_id), sql_quote(db::kSnapshotKindState)));
  std::vector<db::StateSnapshot> out;
  for (const auto& v : r.rows) {
    const auto* blob = std::get_if<db::Blob>(&v[0]);
    if (!blob) continue;
    out.push_back(db::decode_snapshot(blob->bytes));
  }
  return out;
}

RunDetail ReportData::detail(const std::string& run_id) {
  RunDetail d;
  d.cracks = cracks(run_id);
  auto ev = db::run_query(
      db_, fmt::format("SELECT time_s, x_m, y_m, m11, m12, m22, m0_Nm_per_m, mw, type, duration_s "
                       "FROM events WHERE run_id = {} ORDER BY seq",
                       sql_quote(run_id)));
  for (const auto& v : ev.rows) {
    d.events.push_back({value_double(v[0]), value_double(v[1]), value_double(v[2]),
                        value_double(v[3]), value_double(v[4]), value_double(v[5]),
                        value_double(v[6]), value_double(v[7]), value_text(v[8]),
                        value_double(v[9])});
  }
  auto ts = db::run_query(
      db_, fmt::format("SELECT t_s, injection_pressure_Pa, injected_volume_m3, cracks_tensile, "
                       "cracks_shear, events FROM timeseries WHERE run_id = {} ORDER BY seq",
                       sql_quote(run_id)));
  for (const auto& v : ts.rows) {
    d.timeseries.push_back({value_double(v[0]), value_double(v[1]), value_double(v[2]),
                            value_int(v[3]), value_int(v[4]), value_int(v[5])});
  }
  d.snapshots = value_int(
      db::run_query(db_, fmt::format("SELECT count(*) FROM snapshots WHERE run_id = {}",
                                     sql_quote(run_id)))
          .rows.at(0)
          .at(0));
  auto latest = db::run_query(
      db_, fmt::format("SELECT payload FROM snapshots WHERE run_id = {} AND kind = {} AND "
                       "encoding = 'binary' ORDER BY time_s DESC, seq DESC LIMIT 1",
                       sql_quote(run_id), sql_quote(db::kSnapshotKindState)));
  if (!latest.rows.empty()) {
    if (const auto* blob = std::get_if<db::Blob>(&latest.rows[0][0])) {
      d.snapshot = db::decode_snapshot(blob->bytes);
    }
  }
  return d;
}

std::optional<std::string> ReportData::run_status(const std::string& run_id) {
  auto r = db::run_query(
      db_, fmt::format("SELECT status FROM runs WHERE run_id = {}", sql_quote(run_id)));
  if (r.rows.empty()) return std::nullopt;
  return value_text(r.rows[0][0]);
}

std::vector<OutcomeRow> ReportData::outcome_rows(const std::string& study) {
  auto r = db::run_query(
      db_, fmt::format("SELECT o.run_id, o.prefracture, o.class, o.subtype, o.induced_cracks_beyond, "
                       "o.reach_beyond_m, o.strands, o.offset_m, o.pressurised_fraction, o.fluid_volume_m3, "
                       "o.band_tensile_cracks, o.band_shear_cracks, o.slip_m, o.reach_time_s, "
                       "o.breakdown_pressure_Pa, o.max_pressure_Pa, o.injected_volume_m3, o.mass_balance_error, "
                       "o.energy_balance_error, o.cracks_tensile, o.cracks_shear "
                       "FROM outcomes o JOIN (SELECT run_id, min(idx) AS first FROM "
                       "points WHERE study = {} GROUP BY run_id) p ON p.run_id = o.run_id "
                       "ORDER BY p.first, o.prefracture",
                       sql_quote(study)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<OutcomeRow> out;
  for (const auto& v : r.rows) {
    OutcomeRow o;
    o.run_id = value_text(v[0]);
    o.prefracture = value_int(v[1]);
    o.cls = value_text(v[2]);
    o.subtype = value_text(v[3]);
    o.induced_cracks_beyond = value_int(v[4]);
    o.reach_beyond_m = value_double(v[5], nan);
    o.strands = value_int(v[6]);
    o.offset_m = value_double(v[7], nan);
    o.pressurised_fraction = value_double(v[8], nan);
    o.fluid_volume_m3 = value_double(v[9], nan);
    o.band_tensile_cracks = value_int(v[10]);
    o.band_shear_cracks = value_int(v[11]);
    o.slip_m = value_double(v[12], nan);
    o.reach_time_s = value_double(v[13], nan);
    o.breakdown_pressure_Pa = value_double(v[14], nan);
    o.max_pressure_Pa = value_double(v[15], nan);
    o.injected_volume_m3 = value_double(v[16], nan);
    o.mass_balance_error = value_double(v[17], nan);
    o.energy_balance_error = value_double(v[18], nan);
    o.cracks_tensile = value_int(v[19]);
    o.cracks_shear = value_int(v[20]);
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> ReportData::outcome_metrics(const std::string& run_id,
                                                                             std::int64_t prefracture) {
  // metrics_json's members in stored order; text as text, numbers in full,
  // true/false and null as SQLite's json_each gives them (1/0, NULL -> "").
  auto r = db::run_query(
      db_, fmt::format("SELECT j.key, j.value, j.type FROM outcomes o, json_each(o.metrics_json) j "
                       "WHERE o.run_id = {} AND o.prefracture = {} ORDER BY j.id",
                       sql_quote(run_id), prefracture));
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& v : r.rows) {
    const std::string type = value_text(v[2]);
    std::string value = value_text(v[1]);
    if (type == "true" || type == "false") value = type;
    out.emplace_back(value_text(v[0]), value);
  }
  return out;
}

std::string ReportData::study_text(const std::string& study) {
  auto r = db::run_query(db_, fmt::format("SELECT t.text FROM studies s JOIN study_texts t ON "
                                          "t.text_id = s.text_id WHERE s.name = {}",
                                          sql_quote(study)));
  return r.rows.empty() ? std::string() : value_text(r.rows.front()[0]);
}

std::string ReportData::scene_text(const std::string& study) {
  // Databases older than schema version 8 keep no scene file (read-only
  // opens do not upgrade them).
  if (db_.query_int("SELECT count(*) FROM pragma_table_info('studies') WHERE name = 'scene_text_id'") == 0) {
    return {};
  }
  auto r = db::run_query(db_, fmt::format("SELECT t.text FROM studies s JOIN study_texts t ON "
                                          "t.text_id = s.scene_text_id WHERE s.name = {}",
                                          sql_quote(study)));
  return r.rows.empty() ? std::string() : value_text(r.rows.front()[0]);
}

std::vector<FieldRow> ReportData::field_rows(const std::string& study) {
  std::vector<FieldRow> out;
  // Databases older than schema version 7 have no field figures.
  if (db_.query_int("SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = 'field_runs'") == 0) {
    return out;
  }
  auto r = db::run_query(
      db_, fmt::format(
               "SELECT f.point, f.cell, f.seed, f.fidelity, f.run_id, f.fault_class, f.wall_s, f.events, "
               "f.events_shear, f.events_explosive, f.events_implosive, f.events_with_mw, f.shear_share, "
               "f.mw_min, f.mw_max, f.b_mc, f.b_value, f.b_sigma, f.b_events, f.max_pressure_Pa, "
               "f.injected_volume_m3, f.injection_start_s, f.half_length_cracks_m, f.half_length_events_m, "
               "f.half_length_fluid_m, f.events_beyond_fault, f.fault_fluid_m3, f.beyond_fault_fluid_m3, "
               "f.leaked_fluid_m3, f.leaked_share, "
               "(SELECT max(t.t_s) FROM timeseries t WHERE t.run_id = f.run_id), f.b_a, "
               "(SELECT json_extract(r.scene_json, '$.numerics.time_scale') FROM runs r WHERE r.run_id = f.run_id) "
               "FROM field_runs f WHERE f.study = {} AND f.status = 'done' AND f.point = "
               "(SELECT min(q.idx) FROM points q WHERE q.study = f.study AND q.run_id = f.run_id) "
               "ORDER BY f.point",
               sql_quote(study)));
  const double nan = std::nan("");
  for (const auto& v : r.rows) {
    FieldRow f;
    f.point = value_int(v[0]);
    f.cell = value_int(v[1]);
    f.seed = value_int(v[2]);
    f.fidelity = value_text(v[3]);
    f.run_id = value_text(v[4]);
    f.fault_class = value_text(v[5]);
    f.wall_s = value_double(v[6]);
    f.events = value_int(v[7]);
    f.shear = value_int(v[8]);
    f.explosive = value_int(v[9]);
    f.implosive = value_int(v[10]);
    f.events_with_mw = value_int(v[11]);
    f.shear_share = value_double(v[12]);
    f.mw_min = value_double(v[13], nan);
    f.mw_max = value_double(v[14], nan);
    f.b_mc = value_double(v[15], nan);
    f.b_value = value_double(v[16], nan);
    f.b_sigma = value_double(v[17], nan);
    f.b_events = value_int(v[18]);
    f.max_pressure_Pa = value_double(v[19]);
    f.injected_volume_m3 = value_double(v[20]);
    f.injection_start_s = value_double(v[21]);
    f.half_length_cracks_m = value_double(v[22]);
    f.half_length_events_m = value_double(v[23]);
    f.half_length_fluid_m = value_double(v[24]);
    f.events_beyond_fault = value_int(v[25]);
    f.fault_fluid_m3 = value_double(v[26]);
    f.beyond_fault_fluid_m3 = value_double(v[27]);
    f.leaked_fluid_m3 = value_double(v[28]);
    f.leaked_share = value_double(v[29]);
    f.injected_time_s = value_double(v[30]);
    f.b_a = value_double(v[31], nan);
    f.time_scale = value_double(v[32], 1.0);
    out.push_back(std::move(f));
  }
  if (out.empty()) return out;
  auto ax = db::run_query(db_, fmt::format("SELECT point, axis, value FROM point_axes WHERE study = {} "
                                           "ORDER BY point",
                                           sql_quote(study)));
  std::map<std::int64_t, std::vector<std::pair<std::string, std::string>>> axes;
  for (const auto& v : ax.rows) axes[value_int(v[0])].emplace_back(value_text(v[1]), value_text(v[2]));
  for (FieldRow& f : out) {
    if (auto it = axes.find(f.point); it != axes.end()) f.axes = it->second;
  }
  return out;
}

std::vector<MagnitudeRow> ReportData::magnitudes(const std::string& run_id) {
  std::vector<MagnitudeRow> out;
  if (db_.query_int("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'field_magnitudes'") == 0) {
    return out;
  }
  auto r = db::run_query(db_, fmt::format("SELECT mw, count, cumulative FROM field_magnitudes WHERE run_id = {} "
                                          "ORDER BY bin",
                                          sql_quote(run_id)));
  for (const auto& v : r.rows) out.push_back({value_double(v[0]), value_int(v[1]), value_int(v[2])});
  return out;
}

}  // namespace fracmap::report
