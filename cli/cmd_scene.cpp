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

#include <fmt/format.h>

#include "cli/commands.h"
#include "engine/field_metrics.h"
#include "engine/grading.h"
#include "engine/simulation.h"
#include "studies/estimate.h"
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

// JSON number: finite values only (NaN never leaves the engine as a number).
std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{}", v) : std::string("null");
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
    std::string out = fmt::format(
        "{{\"scene\":\"{}\",\"particles\":{},\"bonds\":{},\"steps\":{},\"simulated_time_s\":{},"
        "\"injected_time_s\":{},\"time_scale\":{},\"wall_s\":{},\"dt_s\":{},\"breakdown_pressure_Pa\":{},"
        "\"max_pressure_Pa\":{},\"injected_volume_m3\":{},\"mass_balance_error\":{},"
        "\"energy_balance_error\":{},\"fluid_rebuilds\":{},\"fluid_implicit_steps\":{},\"fluid_at_walls_m3\":{},"
        "\"fluid_enclosed_m3\":{},\"borehole_relocations\":{},\"cavitation\":{},\"cracks_tensile\":{},\"cracks_shear\":{},"
        "\"cracks_in_prefracture\":{},\"events\":{},\"events_shear\":{},\"events_explosive\":{},"
        "\"events_implosive\":{},\"mw_min\":{},\"mw_max\":{},\"moment_units\":\"N*m per metre of "
        "thickness (2D)\",\"class\":\"{}\",\"subtype\":{},\"status\":\"{}\",\"reason\":\"{}\"",
        a.file, r.particles, r.bonds, r.steps, num(r.simulated_time),
        num(injected), num(r.time_scale), num(r.wall_s), num(r.dt),
        num(r.breakdown_pressure), num(r.max_pressure), num(r.injected_volume),
        num(r.mass_balance_error), num(r.energy_balance_error), r.fluid_rebuilds,
        r.fluid_implicit_steps, num(r.fluid_at_walls), num(r.fluid_enclosed), r.borehole_relocations,
        r.cavitation, tensile, shear, in_band,
        r.events.size(), ev_shear, ev_exp, ev_imp, r.events.empty() ? "null" : num(mw_min),
        r.events.empty() ? "null" : num(mw_max), cls, sub.empty() ? "null" : "\"" + sub + "\"",
        engine::to_string(r.status), r.reason);
    out += fmt::format(",\"estimate\":{{\"particles\":{},\"steps\":{},\"particle_steps\":{},\"wall_s\":{},"
                       "\"particle_steps_per_s\":{}}}",
                       num(estimate.largest_particles), num(estimate.largest_steps),
                       num(estimate.particle_steps), num(estimate.wall_s),
                       num(1.0 / estimate.rate.seconds_per_particle_step));
    if (o) {
      const engine::PrefractureMetrics& m = o->metrics;
      out += fmt::format(
          ",\"metrics\":{{\"reached\":{},\"time_reached_s\":{},\"far_cracks\":{},"
          "\"crossing_cracks\":{},\"tip_cracks\":{},\"far_reach_m\":{},\"strands\":{},\"offset_m\":{},"
          "\"pressurised_fraction\":{},\"pressurised_time_s\":{},\"final_pressurised_fraction\":{},"
          "\"fluid_volume_m3\":{},\"max_band_pressure_Pa\":{},"
          "\"normal_stress_Pa\":{},\"shear_stress_Pa\":{},\"band_tensile\":{},\"band_shear\":{},"
          "\"slip_proxy_m\":{},\"hydraulic_cracks\":{},\"cracks_before_injection\":{},",
          m.reached, m.time_reached ? num(*m.time_reached) : "null", m.far_cracks,
          m.crossing_cracks, m.tip_cracks, num(m.far_reach), m.strands, m.offset ? num(*m.offset) : "null",
          num(m.pressurised_fraction), m.pressurised_time ? num(*m.pressurised_time) : "null",
          num(m.final_pressurised_fraction), num(m.fluid_volume), num(m.max_band_pressure),
          num(m.normal_stress), num(m.shear_stress), m.band_tensile, m.band_shear,
          num(m.band_shear_length), m.hydraulic_cracks, m.cracks_before_injection);
      auto opt = [&](const std::optional<double>& v) { return v ? num(*v) : std::string("null"); };
      out += fmt::format(
          "\"rules\":\"{}\",\"arrival_volume_m3\":{},\"volume_after_arrival_m3\":{},"
          "\"dilation_time_s\":{},\"breakout_time_s\":{},\"arrest_time_s\":{},\"decision_time_s\":{},"
          "\"crossed_later\":{},\"settled\":{},\"front_plus_m\":{},\"front_minus_m\":{},"
          "\"away_pressure_Pa\":{},\"band_fluid_fraction\":{},\"band_shear_after_arrival\":{},"
          "\"through_strands\":{},\"tip_strands\":{},\"front_needed_m\":{},"
          "\"band_reading\":\"{}\"}},\"decided_at_s\":{}",
          engine::kClassifyRules, num(m.arrival_volume), num(m.volume_after_arrival), opt(m.dilation_time),
          opt(m.breakout_time), opt(m.arrest_time), opt(m.decision_time), m.crossed_later, m.settled,
          num(m.front_plus), num(m.front_minus), num(m.away_pressure), opt(m.band_fluid_fraction),
          m.band_shear_after_arrival, m.through_strands, m.tip_strands, num(m.front_needed),
          m.read_per_pore ? "pore" : "bin_mean", opt(r.decided_at));
    }
    const engine::GutenbergRichter& gr = field.gutenberg_richter;
    out += fmt::format(
        ",\"field\":{{\"shear_share\":{},\"b_value\":{},\"b_sigma\":{},\"b_mc\":{},\"b_events\":{},"
        "\"half_length_cracks_m\":{},\"half_length_events_m\":{},\"half_length_fluid_m\":{},"
        "\"events_beyond_fault\":{},\"fault_fluid_m3\":{},\"beyond_fault_fluid_m3\":{},"
        "\"leaked_fluid_m3\":{},\"leaked_share\":{},\"magnitudes\":[",
        num(field.shear_share), gr.valid ? num(gr.b) : "null", gr.valid ? num(gr.b_sigma) : "null",
        gr.events > 0 ? num(gr.mc) : "null", gr.events, num(field.half_length_cracks),
        num(field.half_length_events), num(field.half_length_fluid), field.events_beyond_fault,
        num(field.leakage.fault_fluid), num(field.leakage.beyond_fluid), num(field.leakage.leaked_fluid),
        num(field.leakage.leaked_share));
    for (std::size_t k = 0; k < field.magnitudes.size(); ++k) {
      const engine::MagnitudeBin& b = field.magnitudes[k];
      out += fmt::format("{}{{\"mw\":{},\"count\":{},\"cumulative\":{}}}", k ? "," : "", num(b.mw), b.count,
                         b.cumulative);
    }
    out += "]}";
    if (a.profile) {
      out += ",\"profile_s\":{";
      for (std::size_t k = 0; k < r.stage_seconds.size(); ++k) {
        out += fmt::format("{}\"{}\":{}", k ? "," : "", engine::kStageNames[k], num(r.stage_seconds[k]));
      }
      out += "}";
    }
    fmt::print("{}}}\n", out);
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
