#include "studies/estimate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "db/run_queries.h"
#include "engine/genesis.h"
#include "engine/grading.h"

namespace fracmap::study {

namespace {

// Steps allowed for reaching the confinement before injection: the engine
// stops that phase when the walls are at their targets. The scenes measured
// took about 1 000 (tiny_lab, the lab scene at draft; decision 0027); 2e4
// stays as the allowance for bigger specimens, which were not measured.
constexpr double kConfinementSteps = 2.0e4;
// Seconds past which a duration is written "more than 30 000 years".
constexpr double kHuge = 1.0e12;

}  // namespace

double estimated_steps(const engine::Scene& scene) {
  double steps = kConfinementSteps;
  if (scene.inject && scene.injection.duration > 0.0) {
    double dt = scene.numerics.fixed_timestep;
    if (dt <= 0.0) {
      // DESIGN.md: dt ~ safety*sqrt(m/k_sum), m ~ rho*pi*r^2*t*s, k_sum ~ 4*E_c*t.
      const double r = scene.specimen.radius_min;
      const double m = scene.material.density * std::numbers::pi * r * r *
                       std::max(scene.numerics.mass_scaling, 1.0);
      const double k = 4.0 * scene.material.contact_modulus;
      dt = scene.numerics.timestep_safety * std::sqrt(m / k);
    }
    const double scale = std::max(scene.numerics.time_scale, 1.0);
    if (dt > 0.0 && std::isfinite(dt)) steps += scene.injection.duration / (scale * dt);
  }
  return steps;
}

double estimated_particle_steps(const engine::Scene& scene) {
  return static_cast<double>(engine::expected_particle_count(engine::genesis_spec(scene))) *
         estimated_steps(scene);
}

Rate particle_step_rate(const std::vector<db::MeasuredCost>& costs, int threads,
                        const std::map<std::string, double>& estimated) {
  // The study's own runs first, then any; this thread count first, then any.
  for (int pass = 0; pass < 4; ++pass) {
    const bool own = pass < 2, same = pass % 2 == 0;
    if (own && estimated.empty()) continue;
    double wall = 0.0, work = 0.0;
    std::size_t n = 0;
    for (const db::MeasuredCost& c : costs) {
      if (same && c.threads != threads) continue;
      const auto e = estimated.find(c.run_id);
      if (own && e == estimated.end()) continue;
      wall += c.wall_s;
      work += own ? e->second : static_cast<double>(c.particles) * static_cast<double>(c.steps);
      ++n;
    }
    if (work > 0.0 && wall > 0.0) return {wall / work, n, same, own};
  }
  return {};
}

WallEstimate estimate_wall(const std::vector<const engine::Scene*>& scenes, const Rate& rate,
                           int lanes) {
  WallEstimate e;
  e.rate = rate;
  e.runs = scenes.size();
  std::vector<double> cost;
  for (const engine::Scene* s : scenes) {
    const double steps = estimated_steps(*s);
    const double n = static_cast<double>(engine::expected_particle_count(engine::genesis_spec(*s)));
    cost.push_back(n * steps * rate.seconds_per_particle_step);
    e.particle_steps += n * steps;
    if (n * steps > e.largest_particles * e.largest_steps) {
      e.largest_particles = n;
      e.largest_steps = steps;
    }
  }
  // Longest first onto the lane that frees first, as the runner dispatches.
  std::sort(cost.begin(), cost.end(), std::greater<>());
  std::vector<double> lane(static_cast<std::size_t>(std::max(1, lanes)), 0.0);
  for (double c : cost) *std::min_element(lane.begin(), lane.end()) += c;
  e.wall_s = *std::max_element(lane.begin(), lane.end());
  return e;
}

std::string wall_text(double seconds) {
  if (!std::isfinite(seconds) || seconds >= kHuge) return "more than 30 000 years";
  const auto total = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  const long long d = total / 86400, h = total / 3600 % 24, m = total / 60 % 60, s = total % 60;
  if (d > 0) return fmt::format("{}-{:02}:{:02}:{:02}", d, h, m, s);
  return fmt::format("{:02}:{:02}:{:02}", h, m, s);
}

std::string describe(const WallEstimate& e, int jobs, int threads) {
  const double per_s = 1.0 / e.rate.seconds_per_particle_step;
  std::string source =
      e.rate.measured_runs == 0
          ? fmt::format("{:.2g} particle-steps/s, the stated constant (nothing measured yet: the "
                        "wall time is a guess within a factor of a few)", per_s)
          : fmt::format("{:.3g} {}particle-steps/s measured over {} done run(s) {}{}", per_s,
                        e.rate.per_estimate ? "estimated " : "", e.rate.measured_runs,
                        e.rate.per_estimate ? "of this study" : "in this database",
                        e.rate.same_threads ? "" : " at other thread counts");
  return fmt::format("{} run(s), {:.3g} particle-steps (largest {:.0f} particles x {:.0f} steps), "
                     "{} ({:.3g} s) on {} x {} thread(s) at {}",
                     e.runs, e.particle_steps, e.largest_particles, e.largest_steps,
                     (e.wall_s < kHuge ? "about " : "") + wall_text(e.wall_s), e.wall_s, jobs,
                     threads, source);
}

std::optional<double> parse_wall_budget(std::string_view text) {
  auto bad = [&] {
    return std::invalid_argument(fmt::format(
        "--max-wall '{}': expected HH:MM:SS, D-HH:MM:SS or a number of seconds (0: no budget)", text));
  };
  auto number = [&](std::string_view part, long long most) {
    long long v = -1;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || ec != std::errc() || end != part.data() + part.size() || v < 0 || v > most) {
      throw bad();
    }
    return static_cast<double>(v);
  };
  std::string_view rest = text;
  double days = 0.0;
  if (const auto dash = rest.find('-'); dash != std::string_view::npos) {
    days = number(rest.substr(0, dash), 100000);
    rest = rest.substr(dash + 1);
    if (rest.find(':') == std::string_view::npos) throw bad();
  }
  std::vector<std::string_view> parts;
  for (std::size_t at = 0;;) {
    const auto colon = rest.find(':', at);
    parts.push_back(rest.substr(at, colon == std::string_view::npos ? std::string_view::npos : colon - at));
    if (colon == std::string_view::npos) break;
    at = colon + 1;
  }
  double seconds = 0.0;
  if (parts.size() == 1) {
    seconds = number(parts[0], 1000000000000LL);
  } else if (parts.size() == 3) {
    seconds = number(parts[0], 1000000) * 3600.0 + number(parts[1], 59) * 60.0 + number(parts[2], 59);
  } else {
    throw bad();
  }
  seconds += days * 86400.0;
  if (seconds == 0.0) return std::nullopt;
  return seconds;
}

}  // namespace fracmap::study
