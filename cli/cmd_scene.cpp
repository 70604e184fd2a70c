// `fracmap scene FILE`: one simulation of a scene file; prints a summary,
// one JSON object with --json, the time per step stage with --profile, and
// the time series as CSV with --timeseries FILE. Before it starts, the run's
// estimate (studies/estimate.h) goes to stderr (into the JSON with --json)
// and a run estimated above --max-wall is refused.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "db/json_text.h"
#include "engine/field_metrics.h"
#include "engine/grading.h"
#include "engine/simulation.h"
#include "studies/estimate.h"
#include "studies/run_record.h"
#include "studies/scene_file.h"
#include "studies/specimen_cache.h"

namespace fracmap::cli {

namespace {

struct SceneArgs {
  std::string file;
  std::string fidelity;
  std::string cache;
  int threads = 1;
  bool json = false;
  bool profile = false;
  std::string timeseries;  // CSV path, empty: none
  std::uint64_t max_steps = engine::kDefaultStepBudget;
  std::string max_wall = study::wall_text(study::kDefaultMaxWallS);
};

// The time series as CSV (SI units, injected time).
void write_timeseries(const std::string& path, const engine::SimulationResult& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  fmt::print(f, "t_s,injection_pressure_Pa,injected_volume_m3,cracks_tensile,cracks_shear,events,"
                "kinetic_J,strain_J,damping_J,friction_J,boundary_work_J,fluid_work_J,released_J\n");
  for (const engine::TimeSample& t : r.timeseries) {
    fmt::print(f, "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.time, t.injection_pressure,
               t.injected_volume, t.cracks_tensile, t.cracks_shear, t.events, t.kinetic, t.strain,
               t.damping, t.friction, t.boundary_work, t.fluid_work, t.released);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

int run_scene(const SceneArgs& a) {
  engine::Scene scene = study::load_scene_file(a.file, a.fidelity);
  scene.numerics.threads = a.threads;
  std::optional<double> budget;
  try {
    budget = study::parse_wall_budget(a.max_wall);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // No database here: the stated rate (one thread; more threads are faster).
  const study::WallEstimate estimate = study::estimate_wall({&scene}, study::Rate{}, 1);
  if (budget && estimate.wall_s > *budget) {
    fmt::print(stderr,
               "refused: {} is estimated at {}, above --max-wall {}: {}. Nothing was run. Lower the "
               "fidelity (--fidelity), shorten injection.duration_s, or raise the budget "
               "(--max-wall HH:MM:SS, 0 for none)\n",
               a.file, study::wall_text(estimate.wall_s), study::wall_text(*budget),
               study::describe(estimate, 1, a.threads));
    return kExitUsage;
  }
  if (!a.json) fmt::print(stderr, "estimate: {}\n", study::describe(estimate, 1, a.threads));
  if (!a.json && estimate.largest_steps > static_cast<double>(a.max_steps) && a.max_steps > 0) {
    fmt::print(stderr, "warning: {:.0f} steps estimated, more than --max-steps {}: the run will "
               "likely end step_budget_exceeded\n", estimate.largest_steps, a.max_steps);
  }
  study::SpecimenCache cache{a.cache.empty() ? std::filesystem::path{} : std::filesystem::path{a.cache}};
  auto specimen = cache.get(scene.material, engine::genesis_spec(scene), a.threads);
  // A live progress line on a terminal; nothing when stderr is a file or pipe.
  engine::SimulationControl control;
  control.max_steps = a.max_steps;
  const bool tty = isatty(fileno(stderr)) != 0;
  if (tty) {
    control.progress = [](double f) {
      fmt::print(stderr, "\r{:5.1f} %", 100.0 * f);
      std::fflush(stderr);
    };
  }
  engine::SimulationResult r = engine::simulate(scene, *specimen, control);
  if (tty) fmt::print(stderr, "\r        \r");
  if (!a.timeseries.empty()) write_timeseries(a.timeseries, r);

  std::size_t tensile = 0, shear = 0, in_band = 0;
  for (const engine::Crack& c : r.cracks) {
    (c.type == engine::CrackType::tensile ? tensile : shear) += 1;
    in_band += c.in_band;
  }
  const engine::FieldMetrics field = engine::field_metrics(
      scene, r, 0.5 * (specimen->walls[engine::kLeft] + specimen->walls[engine::kRight]),
      0.5 * (specimen->walls[engine::kBottom] + specimen->walls[engine::kTop]));
  const std::size_t ev_shear = field.shear, ev_exp = field.explosive, ev_imp = field.implosive;
  const double mw_min = field.mw_min, mw_max = field.mw_max;
  const engine::PrefractureOutcome* o = r.outcomes.empty() ? nullptr : &r.outcomes.front();
  std::string cls = o ? std::string(engine::to_string(o->cls)) : "none";
  std::string sub = o && o->subtype != engine::CrossSubtype::none ? std::string(engine::to_string(o->subtype)) : "";
  const double injected = (r.simulated_time - r.injection_start) * r.time_scale;
  if (a.json) {
    db::JsonObject out;
    out.add("scene", a.file)
        .add("particles", r.particles)
        .add("bonds", r.bonds)
        .add("steps", r.steps)
        .add("simulated_time_s", r.simulated_time)
        .add("injected_time_s", injected)
        .add("time_scale", r.time_scale)
        .add("wall_s", r.wall_s)
        .add("dt_s", r.dt)
        .add("breakdown_pressure_Pa", r.breakdown_pressure)
        .add("max_pressure_Pa", r.max_pressure)
        .add("injected_volume_m3", r.injected_volume)
        .add("mass_balance_error", r.mass_balance_error)
        .add("energy_balance_error", r.energy_balance_error)
        .add("fluid_rebuilds", r.fluid_rebuilds)
        .add("fluid_implicit_steps", r.fluid_implicit_steps)
        .add("fluid_at_walls_m3", r.fluid_at_walls)
        .add("fluid_enclosed_m3", r.fluid_enclosed)
        .add("borehole_relocations", r.borehole_relocations)
        .add("cavitation", r.cavitation)
        .add("cracks_tensile", tensile)
        .add("cracks_shear", shear)
        .add("cracks_in_prefracture", in_band)
        .add("events", r.events.size())
        .add("events_shear", ev_shear)
        .add("events_explosive", ev_exp)
        .add("events_implosive", ev_imp)
        .add("mw_min", r.events.empty() ? std::nullopt : std::optional<double>(mw_min))
        .add("mw_max", r.events.empty() ? std::nullopt : std::optional<double>(mw_max))
        .add("moment_units", "N*m per metre of thickness (2D)")
        .add("class", cls);
    if (sub.empty()) {
      out.add_null("subtype");
    } else {
      out.add("subtype", sub);
    }
    out.add("status", engine::to_string(r.status)).add("reason", r.reason);
    out.add("estimate", db::JsonObject()
                            .add("particles", estimate.largest_particles)
                            .add("steps", estimate.largest_steps)
                            .add("particle_steps", estimate.particle_steps)
                            .add("wall_s", estimate.wall_s)
                            .add("particle_steps_per_s", 1.0 / estimate.rate.seconds_per_particle_step));
    if (o) {
      const engine::PrefractureMetrics& m = o->metrics;
      db::JsonObject metrics;
      metrics.add("reached", m.reached)
          .add("time_reached_s", m.time_reached)
          .add("far_cracks", m.far_cracks)
          .add("crossing_cracks", m.crossing_cracks)
          .add("tip_cracks", m.tip_cracks)
          .add("far_reach_m", m.far_reach)
          .add("strands", m.strands)
          .add("offset_m", m.offset)
          .add("pressurised_fraction", m.pressurised_fraction)
          .add("pressurised_time_s", m.pressurised_time)
          .add("final_pressurised_fraction", m.final_pressurised_fraction)
          .add("fluid_volume_m3", m.fluid_volume)
          .add("max_band_pressure_Pa", m.max_band_pressure)
          .add("normal_stress_Pa", m.normal_stress)
          .add("shear_stress_Pa", m.shear_stress)
          .add("band_tensile", m.band_tensile)
          .add("band_shear", m.band_shear)
          .add("slip_proxy_m", m.band_shear_length)
          .add("hydraulic_cracks", m.hydraulic_cracks)
          .add("cracks_before_injection", m.cracks_before_injection)
          .add("rules", engine::kClassifyRules)
          .add("arrival_volume_m3", m.arrival_volume)
          .add("volume_after_arrival_m3", m.volume_after_arrival);
      study::add_decision_metrics(metrics, m)
          .add("band_fluid_fraction", m.band_fluid_fraction)
          .add("band_shear_after_arrival", m.band_shear_after_arrival)
          .add("through_strands", m.through_strands)
          .add("tip_strands", m.tip_strands)
          .add("front_needed_m", m.front_needed)
          .add("band_reading", m.read_per_pore ? "pore" : "bin_mean");
      out.add("metrics", metrics).add("decided_at_s", r.decided_at);
    }
    const engine::GutenbergRichter& gr = field.gutenberg_richter;
    std::vector<db::JsonObject> bins;
    for (const engine::MagnitudeBin& b : field.magnitudes) {
      bins.push_back(db::JsonObject().add("mw", b.mw).add("count", b.count).add("cumulative", b.cumulative));
    }
    auto when = [](bool has, double v) { return has ? std::optional<double>(v) : std::nullopt; };
    out.add("field", db::JsonObject()
                         .add("shear_share", field.shear_share)
                         .add("b_value", when(gr.valid, gr.b))
                         .add("b_sigma", when(gr.valid, gr.b_sigma))
                         .add("b_mc", when(gr.events > 0, gr.mc))
                         .add("b_events", gr.events)
                         .add("half_length_cracks_m", field.half_length_cracks)
                         .add("half_length_events_m", field.half_length_events)
                         .add("half_length_fluid_m", field.half_length_fluid)
                         .add("events_beyond_fault", field.events_beyond_fault)
                         .add("fault_fluid_m3", field.leakage.fault_fluid)
                         .add("beyond_fault_fluid_m3", field.leakage.beyond_fluid)
                         .add("leaked_fluid_m3", field.leakage.leaked_fluid)
                         .add("leaked_share", field.leakage.leaked_share)
                         .add("magnitudes", bins));
    if (a.profile) {
      db::JsonObject stages;
      for (std::size_t k = 0; k < r.stage_seconds.size(); ++k) stages.add(engine::kStageNames[k], r.stage_seconds[k]);
      out.add("profile_s", stages);
    }
    fmt::print("{}\n", out.str());
  } else {
    fmt::print("scene {}: {} particles, {} bonds, {} steps, {:.4g} s simulated ({:.4g} s injected), "
               "{:.1f} s wall\n",
               a.file, r.particles, r.bonds, r.steps, r.simulated_time,
               injected, r.wall_s);
    fmt::print("borehole: breakdown {:.3f} MPa, max {:.3f} MPa, injected {:.4g} m^3/m, mass "
               "balance {:.2e}\n",
               r.breakdown_pressure / 1e6, r.max_pressure / 1e6, r.injected_volume,
               r.mass_balance_error);
    fmt::print("fluid: {} network rebuilds, {} implicit steps, {} explicit (sub)steps; {:.3g} m^3/m at the "
               "walls, {:.3g} enclosed, {} borehole relocations; pressure {}\n",
               r.fluid_rebuilds, r.fluid_implicit_steps, r.fluid_explicit_steps, r.fluid_at_walls,
               r.fluid_enclosed, r.borehole_relocations,
               r.cavitation ? "clamped at 0 (fluid.cavitation)" : "free (suction kept)");
    fmt::print("cracks: {} tensile, {} shear, {} in the pre-fracture band\n", tensile, shear, in_band);
    fmt::print("events: {} (shear {}, explosive {}, implosive {}), Mw {} to {} (M0 per metre of "
               "thickness)\n",
               r.events.size(), ev_shear, ev_exp, ev_imp,
               r.events.empty() ? "-" : fmt::format("{:.2f}", mw_min),
               r.events.empty() ? "-" : fmt::format("{:.2f}", mw_max));
    const engine::GutenbergRichter& gr = field.gutenberg_richter;
    fmt::print("field: shear share {:.2f}; b-value {}; half-length {:.3g} m (cracks), {:.3g} m (events), "
               "{:.3g} m (fluid above sigma_h); {} events beyond the pre-fracture; leaked through it "
               "{:.3g} m^3/m ({:.3g} in its band, {:.3g} beyond; {:.1f} % of the injected)\n",
               field.shear_share,
               gr.valid ? fmt::format("{:.2f} +- {:.2f} ({} events, Mc {:.1f})", gr.b, gr.b_sigma, gr.events, gr.mc)
                        : fmt::format("- ({} events above Mc, 50 needed)", gr.events),
               field.half_length_cracks, field.half_length_events, field.half_length_fluid,
               field.events_beyond_fault, field.leakage.leaked_fluid, field.leakage.fault_fluid,
               field.leakage.beyond_fluid, 100.0 * field.leakage.leaked_share);
    std::string when;
    if (o && o->metrics.decision_time) when = fmt::format(" at {:.3g} s", *o->metrics.decision_time);
    if (o && o->metrics.crossed_later) when += fmt::format(", crossed later at {:.3g} s", *o->metrics.breakout_time);
    if (r.decided_at) when += fmt::format("; stopped when decided at {:.3g} s", *r.decided_at);
    fmt::print("class: {}{}{}   status: {}{}\n", cls, sub.empty() ? "" : " (" + sub + ")", when,
               engine::to_string(r.status), r.reason.empty() ? "" : " - " + r.reason);
    if (a.profile) {
      double total = 0.0;
      for (double v : r.stage_seconds) total += v;
      for (std::size_t k = 0; k < r.stage_seconds.size(); ++k) {
        fmt::print("  {:<18} {:8.3f} s {:6.1f}%\n", engine::kStageNames[k], r.stage_seconds[k],
                   total > 0 ? 100.0 * r.stage_seconds[k] / total : 0.0);
      }
    }
  }
  return r.status == engine::RunStatus::ok ? kExitOk : kExitRuntime;
}

}  // namespace

void add_scene(CLI::App& app, Outcome& outcome) {
  static SceneArgs a;
  CLI::App* sub = app.add_subcommand("scene", "Run one simulation of a scene file and print a summary");
  sub->add_option("FILE", a.file, "Scene file (TOML)")->required();
  sub->add_option("--fidelity", a.fidelity, "Fidelity level: draft, fast, standard or paper");
  sub->add_option("--cache", a.cache, "Folder for cached specimens (default: none, in memory)");
  sub->add_option("-t,--threads", a.threads, "Threads for the run")->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_flag("--json", a.json, "Print one JSON object");
  sub->add_flag("--profile", a.profile, "Print the time spent per step stage");
  sub->add_option("--timeseries", a.timeseries, "Write the time series to this CSV file");
  sub->add_option("--max-steps", a.max_steps,
                  "Step budget: past it the run ends with status step_budget_exceeded (0: none)")
      ->capture_default_str();
  sub->add_option("--max-wall", a.max_wall,
                  "Wall-time budget: a run estimated above it (printed before it starts: particles x "
                  "steps at the stated rate of 1.5e6 particle-steps/s) is refused, exit code 2. "
                  "HH:MM:SS, D-HH:MM:SS or seconds; 0: none")
      ->capture_default_str();
  sub->callback([&outcome] { outcome.exit_code = run_scene(a); });
}

}  // namespace fracmap::cli
