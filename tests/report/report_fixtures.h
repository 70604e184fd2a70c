#pragma once
// A small study written through db::Writer from hand-built, realistic
// records: runs across theta and dsigma with every class, a failed run and
// pending runs; cracks, events, time series and state snapshots.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "db/snapshot_payload.h"
#include "engine/materials.h"
#include "db/writer.h"
#include "tests/db/db_fixtures.h"

namespace fracmap::report::test {

using db::test::kPi;

// A 0.15 x 0.15 m specimen: particles on a jittered grid, a borehole at the
// centre, a band along theta through (cx + 0.04, cy), pressure falling off
// with distance from the borehole.
inline engine::Snapshot make_snapshot(double time, double theta, double pressure_scale) {
  engine::Snapshot s;
  s.time = time;
  const double cx = 0.075, cy = 0.075, r = 0.0022, rbh = 0.008;
  for (int i = 0; i < 34; ++i) {
    for (int j = 0; j < 34; ++j) {
      double x = 0.0025 + 0.0044 * i + 0.0004 * std::sin(7.0 * i + 3.0 * j);
      double y = 0.0025 + 0.0044 * j + 0.0004 * std::cos(5.0 * i + 11.0 * j);
      double dist = std::hypot(x - cx, y - cy);
      if (dist < rbh) continue;
      s.x.push_back(x);
      s.y.push_back(y);
      s.radius.push_back(r * (0.8 + 0.2 * std::fabs(std::sin(3.0 * i + j))));
      s.vx.push_back(1e-4 * (x - cx));
      s.vy.push_back(-2e-4 * (y - cy));
      double p = dist < 0.03 ? pressure_scale * (1.0 - dist / 0.03) : 0.0;
      s.pressure.push_back(p);
      double dx = x - (cx + 0.04), dy = y - cy;
      double along = dx * std::cos(theta) + dy * std::sin(theta);
      double across = -dx * std::sin(theta) + dy * std::cos(theta);
      s.in_band.push_back(std::fabs(along) <= 0.04 && std::fabs(across) <= 0.0025 + r ? 1 : 0);
    }
  }
  s.cracks = 40;
  return s;
}

inline db::SnapshotExtras make_extras(const engine::Snapshot& s, bool with_sections) {
  db::SnapshotExtras e;
  e.has_centre = true;
  e.centre_x = 0.075;
  e.centre_y = 0.075;
  if (!with_sections) return e;
  for (std::uint32_t i = 0; i + 1 < s.x.size(); i += 3) e.bonds.push_back({i, i + 1});
  e.domains = {{0.08, 0.075, 9.5e6, 2e-6}, {0.09, 0.07, 7.0e6, 1.5e-6}, {0.1, 0.08, 3e6, 1e-6}};
  return e;
}

// Resolved scene JSON (canonical shape, SI) with the lab/fast calibrated
// micro-parameters, a borehole and one pre-fracture.
inline std::string scene(double theta_deg, double sH_MPa, double sh_MPa, double alpha, int seed,
                         const std::string& fidelity = "fast") {
  const engine::Material& m = engine::find_calibrated("lab", "fast")->micro;
  return fmt::format(
      R"({{"borehole_radius":0.008,"fidelity":"{}","material":{{"bond_shear_mean":{},)"
      R"("bond_tensile_mean":{},"contact_modulus":{},"friction":0.5}},)"
      R"("prefractures":[{{"aperture_ratio":2,"distance":0.04,"half_length":0.04,)"
      R"("strength_ratio":{},"theta":{},"thickness":0.005}}],"sigma_H":{},"sigma_h":{},)"
      R"("specimen":{{"height":0.15,"radius_min":0.00185,"seed":{},"width":0.15}}}})",
      fidelity, m.bond_shear_mean, m.bond_tensile_mean, m.contact_modulus, alpha,
      theta_deg * kPi / 180.0, sH_MPa * 1e6, sh_MPa * 1e6, seed);
}

struct Cell {
  double theta_deg, sigma_H, sigma_h;  // deg, MPa
  const char* result;                  // class, "failed" or "pending"
  const char* subtype;
};

// Eleven points, two seeds at one cell, alpha 0.5 and one point at alpha 1.
inline const std::vector<Cell>& cells() {
  static const std::vector<Cell> c = {
      {30, 8, 5, "arrest", ""},       {30, 13, 3, "dilate", ""},
      {45, 10, 5, "dilate", ""},      {60, 10, 3, "cross", "offset"},
      {60, 13, 3, "cross", "single"}, {90, 10, 5, "cross", "multiple"},
      {90, 13, 3, "cross", "single"}, {90, 8, 5, "not_reached", ""},
      {45, 13, 3, "failed", ""},      {60, 8, 5, "pending", ""},
      {90, 10, 3, "pending", ""},
  };
  return c;
}

inline std::string point_run_id(std::size_t i, const std::string& prefix = "run") {
  return fmt::format("{}{:04d}abcdef", prefix, i);
}

inline db::RunRecord make_run_record(std::size_t i, const Cell& c, const std::string& prefix = "run") {
  db::RunRecord r;
  r.run_id = point_run_id(i, prefix);
  const std::string res = c.result;
  r.status = res == "failed" ? db::RunStatus::failed : db::RunStatus::done;
  if (res == "failed") r.reason = "numerical: particle velocity above limit at step 41230";
  r.timings = {12.5 + static_cast<double>(i), 0.8, 41230 + static_cast<std::int64_t>(i), 1100};
  r.provenance = {"fracmap-model-1", "4cc1181", "GCC 12.2.0",
                  {{"SQLite", "3.40.1"}, {"cairo", "1.16.0"}}, "node-a", 2, 210000000};
  const double theta = c.theta_deg * kPi / 180.0;
  if (res != "failed") {
    db::OutcomeRecord o;
    o.prefracture = 0;
    o.cls = res == "cross"    ? db::OutcomeClass::cross
            : res == "dilate" ? db::OutcomeClass::dilate
            : res == "arrest" ? db::OutcomeClass::arrest
                              : db::OutcomeClass::not_reached;
    o.subtype = c.subtype;
    o.induced_cracks_beyond = res == "cross" ? 14 : 0;
    o.reach_beyond_m = res == "cross" ? 0.018 : 0.0;
    o.strands = std::string(c.subtype) == "multiple" ? 2 : (res == "cross" ? 1 : 0);
    if (std::string(c.subtype) == "offset") o.offset_m = 0.006;
    o.pressurised_fraction = res == "dilate" ? 0.7 : 0.1;
    o.fluid_volume_m3 = 2e-7;
    o.band_tensile_cracks = 6;
    o.band_shear_cracks = 3;
    o.slip_m = 1e-5;
    if (res != "not_reached") o.reach_time_s = 0.35;
    o.breakdown_pressure_Pa = 14.2e6;
    o.max_pressure_Pa = 14.9e6;
    o.injected_volume_m3 = 8e-7;
    o.mass_balance_error = 1e-9;
    o.energy_balance_error = 2e-3;
    o.cracks_tensile = 31;
    o.cracks_shear = 9;
    o.metrics_json = R"({"rules":"3","reached":true,"far_cracks":3,"normal_stress_Pa":9.5e6,)"
                     R"("arrival_along_m":0.012,"dilation_time_s":null,"final_pressurised_fraction":0.25})";
    r.outcomes.push_back(o);
  }
  const std::size_t ncracks = res == "failed" ? 6 : 40;
  for (std::size_t k = 0; k < ncracks; ++k) {
    engine::Crack cr{};
    double t = 0.3 * static_cast<double>(k) / static_cast<double>(ncracks);
    double along = 0.002 + 0.0012 * static_cast<double>(k);
    cr.time = 0.4 + t;
    cr.x = 0.075 + 0.008 + along;  // from the borehole wall along +x
    cr.y = 0.075 + 0.0015 * std::sin(static_cast<double>(k));
    cr.angle = 0.5 * kPi + 0.2 * std::sin(3.0 * static_cast<double>(k));
    cr.size = 0.0036;
    cr.energy = 2e-4;
    cr.a = static_cast<std::uint32_t>(k);
    cr.b = static_cast<std::uint32_t>(k + 35);
    cr.bond = static_cast<std::uint32_t>(k);
    cr.type = k % 4 == 3 ? engine::CrackType::shear : engine::CrackType::tensile;
    cr.in_band = k > 30 ? 1 : 0;
    r.cracks.push_back(cr);
  }
  for (int k = 0; k < 5; ++k) {
    db::EventRecord e;
    e.time_s = 0.42 + 0.05 * k;
    e.x_m = 0.09 + 0.004 * k;
    e.y_m = 0.075 + 0.002 * k;
    e.duration_s = 2e-4;
    e.n_cracks = 2 + k;
    e.n_tensile = 1 + k;
    e.n_shear = 1;
    e.m11 = (k % 2 ? 1.0 : -0.4) * 1e3 * (k + 1);
    e.m12 = 300.0 * k;
    e.m22 = (k % 2 ? -0.3 : 0.8) * 1e3 * (k + 1);
    e.m0_Nm_per_m = 1e3 * (k + 1);
    e.mw = (2.0 / 3.0) * std::log10(e.m0_Nm_per_m) - 6.0;
    e.type = k % 2 ? db::EventType::shear : db::EventType::explosive;
    r.events.push_back(e);
  }
  for (int k = 0; k <= 20; ++k) {
    db::TimeSample t;
    t.t_s = 0.04 * k;
    double rise = std::min(1.0, t.t_s / 0.4);
    t.injection_pressure_Pa = k * 0.04 <= 0.4 ? 14.2e6 * rise : 14.2e6 - 4e6 * (t.t_s - 0.4);
    t.injected_volume_m3 = 1e-6 * t.t_s;
    t.cracks_tensile = t.t_s < 0.4 ? 0 : static_cast<std::int64_t>((t.t_s - 0.4) * 75);
    t.cracks_shear = t.t_s < 0.4 ? 0 : static_cast<std::int64_t>((t.t_s - 0.4) * 25);
    t.events = t.t_s < 0.4 ? 0 : k - 10;
    r.timeseries.push_back(t);
  }
  if (res != "failed") {
    engine::Snapshot s1 = make_snapshot(0.4, theta, 1.2e7);
    engine::Snapshot s2 = make_snapshot(0.8, theta, 1.4e7);
    r.snapshots.push_back(db::snapshot_record(s1, make_extras(s1, i == 3)));
    r.snapshots.push_back(db::snapshot_record(s2, make_extras(s2, i == 3)));
  }
  return r;
}

// Writes the study; returns the number of points (= runs). A fidelity other
// than "fast" gets its own run ids (prefix = the fidelity) and the cells of
// `changed` (point indices) become arrests there.
inline std::size_t write_study(const std::string& db_path, const std::string& name = "mini",
                               const std::string& fidelity = "fast",
                               const std::vector<std::size_t>& changed = {}) {
  db::StudyRecord st{name, "[study]\nname = \"mini\"\n", {}};
  std::vector<Cell> cs = cells();
  for (std::size_t i : changed) cs[i].result = "arrest", cs[i].subtype = "";
  const std::string prefix = fidelity == "fast" ? "run" : fidelity;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    double alpha = i == 7 ? 1.0 : 0.5;
    st.points.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(i),
                         fmt::format(R"({{"theta_deg":{},"sigma_H":{}}})", cs[i].theta_deg,
                                     cs[i].sigma_H),
                         point_run_id(i, prefix),
                         scene(cs[i].theta_deg, cs[i].sigma_H, cs[i].sigma_h, alpha,
                               static_cast<int>(i % 2) + 1, fidelity)});
  }
  db::Writer w(db_path);
  w.register_study(st).get();
  for (std::size_t i = 0; i < cs.size(); ++i) {
    if (std::string(cs[i].result) == "pending") continue;
    w.mark_running(point_run_id(i, prefix), name, 2).get();
    w.write_run(make_run_record(i, cs[i], prefix)).get();
  }
  w.close();
  return cs.size();
}

// Two axes (viscosity x theta) at (13, 3) MPa, seeds 1-3: four cells of
// three runs. Classes per cell (theta 30 / 90 at 135 mPa*s, then at 1):
// arrest x3; cross, cross, dilate; dilate, dilate, pending; cross x2 and a failed run.
// Returns the runs.
inline std::size_t write_seeds_study(const std::string& db_path, const std::string& name = "seeds") {
  db::StudyRecord st{name, "[study]\nname = \"seeds\"\nseeds = [1, 2, 3]\n", {}};
  const std::vector<std::vector<const char*>> results = {{"arrest", "arrest", "arrest"},
                                                         {"cross", "cross", "dilate"},
                                                         {"dilate", "dilate", "pending"},
                                                         {"cross", "failed", "cross"}};
  std::vector<Cell> runs;
  std::size_t i = 0;
  for (double viscosity : {135.0, 1.0}) {
    for (double theta : {30.0, 90.0}) {
      const std::size_t cell = i / 3;
      for (int seed = 1; seed <= 3; ++seed, ++i) {
        std::string sc = scene(theta, 13, 3, 0.5, seed);
        // The viscosity into the scene, so the cells differ in it as real ones do.
        sc.insert(1, fmt::format(R"("fluid":{{"viscosity":{}}},)", viscosity * 1e-3));
        st.points.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(cell),
                             fmt::format(R"({{"viscosity_mPa_s":{},"theta_deg":{}}})", viscosity, theta),
                             point_run_id(i, "seed"), sc});
        runs.push_back({theta, 13, 3, results[cell][static_cast<std::size_t>(seed - 1)], ""});
      }
    }
  }
  db::Writer w(db_path);
  w.register_study(st).get();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (std::string(runs[k].result) == "pending") continue;
    w.mark_running(point_run_id(k, "seed"), name, 2).get();
    w.write_run(make_run_record(k, runs[k], "seed")).get();
  }
  w.close();
  return runs.size();
}

}  // namespace fracmap::report::test
