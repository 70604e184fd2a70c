#include "studies/run_record.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "db/band_trace.h"
#include "db/json_text.h"
#include "engine/classify.h"
#include "studies/canonical.h"
#include "studies/field_rows.h"

namespace fracmap::study {

namespace {

std::string axes_json(const StudyPoint& p) {
  std::string out = "{";
  for (std::size_t i = 0; i < p.values.size(); ++i) {
    if (i) out += ",";
    out += json_quote(p.values[i].axis) + ":" + p.values[i].json;
  }
  return out + "}";
}

}  // namespace

db::JsonObject& add_decision_metrics(db::JsonObject& j, const engine::PrefractureMetrics& m) {
  return j.add("dilation_time_s", m.dilation_time)
      .add("breakout_time_s", m.breakout_time)
      .add("arrest_time_s", m.arrest_time)
      .add("decision_time_s", m.decision_time)
      .add("crossed_later", m.crossed_later)
      .add("settled", m.settled)
      .add("front_plus_m", m.front_plus)
      .add("front_minus_m", m.front_minus)
      .add("away_pressure_Pa", m.away_pressure);
}

namespace {

// Every metric behind an outcome that has no column of its own, and the
// rules that made it (docs/decisions/0016). The keys and their order are
// the stored format: readers and `fracmap query` name them.
std::string outcome_metrics_json(const engine::PrefractureOutcome& o, const engine::SimulationResult& r) {
  const engine::PrefractureMetrics& m = o.metrics;
  const auto zero_moment = std::count_if(r.events.begin(), r.events.end(),
                                         [](const engine::SeismicEvent& e) { return !std::isfinite(e.mw); });
  db::JsonObject j;
  j.add("rules", engine::kClassifyRules)
      .add("far_cracks", m.far_cracks)
      .add("tip_cracks", m.tip_cracks)
      .add("hydraulic_cracks", m.hydraulic_cracks)
      .add("reached", m.reached)
      .add("normal_stress_Pa", m.normal_stress)
      .add("shear_stress_Pa", m.shear_stress)
      .add("max_band_pressure_Pa", m.max_band_pressure)
      .add("band_shear_length_m", m.band_shear_length)
      .add("cracks_before_injection", m.cracks_before_injection)
      .add("events", r.events.size())
      .add("events_zero_moment", zero_moment)
      .add("particle_diameter_m", r.particle_diameter)
      .add("injection_start_s", r.injection_start)
      .add("final_pressurised_fraction", m.final_pressurised_fraction)
      .add("pressurised_time_s", m.pressurised_time)
      .add("arrival_along_m", m.arrival_along)
      .add("arrival_volume_m3", m.arrival_volume)
      .add("time_after_arrival_s", m.time_after_arrival)
      .add("volume_after_arrival_m3", m.volume_after_arrival);
  add_decision_metrics(j, m)
      .add("borehole_pressure_end_Pa", m.borehole_pressure)
      .add("band_fluid_fraction", m.band_fluid_fraction)
      .add("band_shear_after_arrival", m.band_shear_after_arrival)
      .add("through_strands", m.through_strands)
      .add("tip_strands", m.tip_strands)
      .add("decided_at_s", r.decided_at)
      .add("front_needed_m", m.front_needed)
      .add("band_reading", m.read_per_pore ? "pore" : "bin_mean")
      .add("band_slip_m", m.slip)  // measured (the trace's side motion, model 9 on); null before
      .add("band_opening_m", m.band_opening)
      .add("intersection_along_m", m.intersection_along)
      .add("zone_lo_along_m", m.zone_lo_along)
      .add("zone_hi_along_m", m.zone_hi_along);
  return j.str();
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool finite_snapshot(const engine::Snapshot& s) {
  return std::isfinite(s.time) && all_finite(s.x) && all_finite(s.y) && all_finite(s.radius) &&
         all_finite(s.vx) && all_finite(s.vy) && all_finite(s.pressure);
}

db::TimeSample to_record(const engine::TimeSample& s, bool energy) {
  db::TimeSample t;
  t.t_s = s.time;
  t.injection_pressure_Pa = s.injection_pressure;
  t.injected_volume_m3 = s.injected_volume;
  t.cracks_tensile = s.cracks_tensile;
  t.cracks_shear = s.cracks_shear;
  t.events = s.events;
  if (energy) {
    t.boundary_work_J = s.boundary_work;
    t.fluid_work_J = s.fluid_work;
    t.strain_J = s.strain;
    t.kinetic_J = s.kinetic;
    t.damping_J = s.damping;
    t.friction_J = s.friction;
    t.released_J = s.released;
  }
  return t;
}

}  // namespace

db::RunRecord make_run_record(const StudyPoint& point, const engine::SimulationResult& r,
                              const db::Provenance& provenance, const db::SnapshotExtras& extras,
                              std::string& error) {
  db::RunRecord rec;
  rec.run_id = point.run_id;
  rec.status = db::RunStatus::done;
  rec.timings.simulated_time_s = r.simulated_time;
  rec.timings.steps = static_cast<std::int64_t>(r.steps);
  rec.timings.particles = static_cast<std::int64_t>(r.particles);
  rec.provenance = provenance;
  rec.cracks = r.cracks;
  // Run-level results: their own row, and repeated on each outcome row.
  db::RunResults& sum = rec.results;
  if (point.scene.inject) {
    sum.breakdown_pressure_Pa = r.breakdown_pressure;
    sum.max_pressure_Pa = r.max_pressure;
    sum.injected_volume_m3 = r.injected_volume;
    sum.fluid_at_walls_m3 = r.fluid_at_walls;
    sum.fluid_enclosed_m3 = r.fluid_enclosed;
    sum.borehole_relocations = static_cast<std::int64_t>(r.borehole_relocations);
    sum.cavitation = r.cavitation;
    sum.decided_at_s = r.decided_at;
  }
  sum.mass_balance_error = r.mass_balance_error;
  sum.energy_balance_error = r.energy_balance_error;
  for (const engine::Crack& c : r.cracks) {
    (c.type == engine::CrackType::tensile ? sum.cracks_tensile : sum.cracks_shear) += 1;
  }
  sum.events = std::count_if(r.events.begin(), r.events.end(),
                             [](const engine::SeismicEvent& e) { return std::isfinite(e.mw); });
  for (std::size_t k = 0; k < r.outcomes.size(); ++k) {
    const engine::PrefractureOutcome& o = r.outcomes[k];
    const engine::PrefractureMetrics& m = o.metrics;
    db::OutcomeRecord out;
    out.prefracture = static_cast<int>(k);
    out.cls = static_cast<db::OutcomeClass>(static_cast<std::uint8_t>(o.cls));
    if (o.subtype != engine::CrossSubtype::none) out.subtype = std::string(engine::to_string(o.subtype));
    out.induced_cracks_beyond = static_cast<std::int64_t>(m.crossing_cracks);
    out.reach_beyond_m = m.far_reach;
    out.strands = static_cast<std::int64_t>(m.strands);
    out.offset_m = m.offset;
    out.pressurised_fraction = m.pressurised_fraction;
    out.fluid_volume_m3 = m.fluid_volume;
    out.band_tensile_cracks = static_cast<std::int64_t>(m.band_tensile);
    out.band_shear_cracks = static_cast<std::int64_t>(m.band_shear);
    out.slip_m = m.slip.value_or(m.band_shear_length);
    out.reach_time_s = m.time_reached;
    out.breakdown_pressure_Pa = sum.breakdown_pressure_Pa;
    out.max_pressure_Pa = r.max_pressure;
    out.injected_volume_m3 = r.injected_volume;
    out.mass_balance_error = sum.mass_balance_error;
    out.energy_balance_error = sum.energy_balance_error;
    out.cracks_tensile = sum.cracks_tensile;
    out.cracks_shear = sum.cracks_shear;
    out.metrics_json = outcome_metrics_json(o, r);
    rec.outcomes.push_back(std::move(out));
  }
  for (const engine::SeismicEvent& e : r.events) {
    // An event whose forces never changed has M0 = 0 and no magnitude; the
    // database stores finite values only (counted in the outcome metrics).
    if (!std::isfinite(e.mw)) continue;
    db::EventRecord ev;
    ev.time_s = e.time;
    ev.x_m = e.x;
    ev.y_m = e.y;
    ev.duration_s = e.duration;
    ev.n_tensile = static_cast<std::int64_t>(e.cracks_tensile);
    ev.n_shear = static_cast<std::int64_t>(e.cracks_shear);
    ev.n_cracks = ev.n_tensile + ev.n_shear;
    ev.m11 = e.m11;
    ev.m12 = e.m12;
    ev.m22 = e.m22;
    ev.m0_Nm_per_m = e.m0;
    ev.mw = e.mw;
    ev.type = static_cast<db::EventType>(static_cast<std::uint8_t>(e.type));
    rec.events.push_back(ev);
  }
  // The field figures (docs/decisions/0026): runs against a fault only.
  if (extras.has_centre) rec.field = field_record(point.scene, r, extras.centre_x, extras.centre_y);
  const bool energy = point.scene.outputs.energy;
  rec.timeseries.reserve(r.timeseries.size());
  for (const engine::TimeSample& s : r.timeseries) rec.timeseries.push_back(to_record(s, energy));
  for (const engine::Snapshot& s : r.snapshots) {
    if (!finite_snapshot(s)) {
      error = fmt::format("non-finite values in the snapshot at t = {} s", s.time);
      return rec;
    }
    rec.snapshots.push_back(db::snapshot_record(s, extras));
  }
  // For reclassification (fracmap classify): the final pore-pressure field
  // and the band traces.
  auto store_field = [&](const std::vector<engine::PressureSample>& samples, double time,
                         const char* kind) {
    engine::Snapshot at;
    at.time = time;
    at.cracks = static_cast<std::size_t>(
        std::count_if(r.cracks.begin(), r.cracks.end(),
                      [&](const engine::Crack& c) { return c.time - r.injection_start <= time; }));
    db::SnapshotExtras field;
    field.centre_x = extras.centre_x;
    field.centre_y = extras.centre_y;
    field.has_centre = extras.has_centre;
    field.domains.reserve(samples.size());
    for (const engine::PressureSample& d : samples) {
      if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.pressure) ||
          !std::isfinite(d.volume)) {
        error = fmt::format("non-finite values in the pressure field at t = {} s", time);
        return false;
      }
      field.domains.push_back({d.x, d.y, d.pressure, d.volume});
    }
    db::SnapshotRecord fr = db::snapshot_record(at, field);
    fr.kind = kind;
    rec.snapshots.push_back(std::move(fr));
    return true;
  };
  if (!r.final_pressure.empty()) {
    if (!store_field(r.final_pressure, r.final_pressure_time, db::kSnapshotKindFinalFluid)) return rec;
  }
  // Each pre-fracture's band trace: what the classification read.
  for (std::size_t k = 0; k < r.band_trace.size(); ++k) {
    if (r.band_trace[k].empty()) continue;
    db::SnapshotRecord tr;
    tr.time_s = r.band_trace[k].back().time;
    tr.kind = db::kSnapshotKindBandTrace;
    tr.binary = false;
    try {
      tr.payload = db::band_trace_json(k, r.band_trace[k]);
    } catch (const db::Error& e) {
      error = e.what();
      return rec;
    }
    rec.snapshots.push_back(std::move(tr));
  }
  return rec;
}

db::StudyRecord study_record(const Study& study) {
  db::StudyRecord record;
  record.name = study.name;
  record.text = study.source_text;
  record.scene_text = study.scene_text;
  for (const StudyPoint& p : study.points) {
    record.points.push_back({static_cast<std::int64_t>(p.index), static_cast<std::int64_t>(p.cell),
                             axes_json(p), p.run_id, p.canonical_json});
  }
  return record;
}

}  // namespace fracmap::study
