#pragma once
// What the report reads from the database, through one guarded read-only
// connection (db::open_guarded): the map rows of a study, each run's
// provenance and scene parameters, and per-run cracks, events, time series
// and the latest state snapshot.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "db/query.h"
#include "db/snapshot_payload.h"
#include "engine/bonds.h"

namespace fracmap::report {

// One row of the interaction_map view.
struct MapRow {
  std::int64_t point = 0;
  std::int64_t cell = 0;  // the point without its seed (docs/decisions/0019)
  double theta_deg = 0.0, sigma_H_MPa = 0.0, sigma_h_MPa = 0.0, dsigma_MPa = 0.0;
  double alpha = 0.0, beta = 0.0;
  std::int64_t seed = 0;
  std::string fidelity;
  std::int64_t prefracture = 0;
  std::string cls;      // empty: no outcome
  std::string subtype;  // empty: none
  bool crossed_later = false;  // dilate or arrest, broken through later (rules 2)
  std::string status;
  std::string run_id;
  // Every axis of the study at this point: name as written, value as stored
  // (a number, or JSON text for a linked axis), from the point_axes view.
  std::vector<std::pair<std::string, std::string>> axes;
};

struct PrefractureGeometry {
  double theta = 0.0, distance = 0.0, half_length = 0.0, thickness = 0.0;  // rad, m
  double alpha = 0.0, beta = 0.0;
};

// Scene values the figures and the analytic criteria need (SI; NaN when
// the scene JSON lacks them).
struct SceneParams {
  double friction = 0.5;
  double bond_tensile_mean = 0.0, bond_shear_mean = 0.0, contact_modulus = 0.0;
  double borehole_radius = 0.0, width = 0.0, height = 0.0;
  double sigma_H = 0.0, sigma_h = 0.0;
  double time_scale = 1.0;  // numerics.time_scale: injected s per mechanical s (decision 0009)
  std::string snapshot_times;  // outputs.snapshot_times as "4, 8, 12" (s since injection start)
  std::vector<PrefractureGeometry> prefractures;
};

struct RunInfo {
  std::string run_id;
  std::string status, reason;
  SceneParams scene;
  // Provenance and timings, as stored (text; empty for NULL), in column order.
  std::vector<std::string> provenance_columns;
  std::vector<std::string> provenance;
};

struct TimeRow {
  double t_s = 0.0, injection_pressure_Pa = 0.0, injected_volume_m3 = 0.0;
  std::int64_t cracks_tensile = 0, cracks_shear = 0, events = 0;
};

struct EventRow {
  double time_s = 0.0, x_m = 0.0, y_m = 0.0;
  double m11 = 0.0, m12 = 0.0, m22 = 0.0, m0 = 0.0, mw = 0.0;
  std::string type;
  double duration_s = 0.0;
};

// One field_runs row (db/schema.cpp version 7), SI; the optional figures
// are NaN where NULL.
struct FieldRow {
  std::int64_t point = 0, cell = 0, seed = 0;
  std::string fidelity, run_id, fault_class;
  std::vector<std::pair<std::string, std::string>> axes;  // as MapRow::axes
  double wall_s = 0.0;
  std::int64_t events = 0, shear = 0, explosive = 0, implosive = 0, events_with_mw = 0;
  double shear_share = 0.0, mw_min = 0.0, mw_max = 0.0;
  double b_mc = 0.0, b_value = 0.0, b_sigma = 0.0, b_a = 0.0;
  std::int64_t b_events = 0;
  double max_pressure_Pa = 0.0, injected_volume_m3 = 0.0, injection_start_s = 0.0;
  double half_length_cracks_m = 0.0, half_length_events_m = 0.0, half_length_fluid_m = 0.0;
  std::int64_t events_beyond_fault = 0;
  double fault_fluid_m3 = 0.0, beyond_fault_fluid_m3 = 0.0, leaked_fluid_m3 = 0.0, leaked_share = 0.0;
  double injected_time_s = 0.0;  // the last time-series sample: how long it injected
  double time_scale = 1.0;       // numerics.time_scale of its scene
};

// One outcomes row (SI; NaN where NULL).
struct OutcomeRow {
  std::string run_id;
  std::int64_t prefracture = 0;
  std::string cls, subtype;
  std::int64_t induced_cracks_beyond = 0, strands = 0, band_tensile_cracks = 0, band_shear_cracks = 0;
  std::int64_t cracks_tensile = 0, cracks_shear = 0;
  double reach_beyond_m = 0.0, offset_m = 0.0, pressurised_fraction = 0.0, fluid_volume_m3 = 0.0, slip_m = 0.0;
  double reach_time_s = 0.0, breakdown_pressure_Pa = 0.0, max_pressure_Pa = 0.0, injected_volume_m3 = 0.0;
  double mass_balance_error = 0.0, energy_balance_error = 0.0;
};

struct MagnitudeRow {
  double mw = 0.0;
  std::int64_t count = 0, cumulative = 0;
};

struct RunDetail {
  std::vector<engine::Crack> cracks;
  std::vector<EventRow> events;
  std::vector<TimeRow> timeseries;
  std::optional<db::StateSnapshot> snapshot;  // the latest of kind "state"
  std::int64_t snapshots = 0;                 // rows of any kind
};

class ReportData {
 public:
  // Opens the database read-only. Throws db::NotFound / db::SchemaError.
  explicit ReportData(const std::string& db_path);
  std::vector<std::string> studies();
  std::vector<MapRow> map(const std::string& study);
  // Distinct runs of the study's points, in point order.
  std::vector<RunInfo> runs(const std::string& study);
  RunDetail detail(const std::string& run_id);
  // All snapshots of kind "state" of a run, decoded, in time order.
  std::vector<db::StateSnapshot> state_snapshots(const std::string& run_id);
  std::vector<engine::Crack> cracks(const std::string& run_id);
  std::optional<std::string> run_status(const std::string& run_id);
  // outcomes rows of the study's runs, in point order, then pre-fracture.
  std::vector<OutcomeRow> outcome_rows(const std::string& study);
  // The members of one outcome's metrics_json: name and value as text
  // (true/false as words, null as "").
  std::vector<std::pair<std::string, std::string>> outcome_metrics(const std::string& run_id,
                                                                   std::int64_t prefracture);
  // The study file's text as registered (empty when unknown).
  std::string study_text(const std::string& study);
  // The scene file the study's `scene` names, as registered (schema 8); empty
  // for a preset, or for a study registered before version 8.
  std::string scene_text(const std::string& study);
  // field_runs rows of the study, done runs only, in point order (one per run).
  std::vector<FieldRow> field_rows(const std::string& study);
  std::vector<MagnitudeRow> magnitudes(const std::string& run_id);
  db::Connection& connection() { return db_; }

 private:
  db::Connection db_;
};

// SQL string literal with quotes doubled.
std::string sql_quote(const std::string& s);
// Conversions from query values (NULL gives the fallback / empty).
double value_double(const db::Value& v, double fallback = 0.0);
std::int64_t value_int(const db::Value& v, std::int64_t fallback = 0);
std::string value_text(const db::Value& v);

}  // namespace fracmap::report
