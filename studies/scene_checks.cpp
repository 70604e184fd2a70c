#include "studies/scene_checks.h"

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <string_view>

#include <fmt/format.h>

#include "engine/grading.h"
#include "studies/canonical.h"
#include "studies/scene_schema.h"

namespace fracmap::study::detail {

namespace {

constexpr std::size_t kMaxParticles = 5'000'000;
constexpr double kMinParticles = 50;

}  // namespace

void check_scene(const engine::Scene& s, const std::map<std::string, Location>& set_at,
                 const Location& origin, Diagnostics& d) {
  auto where = [&](std::initializer_list<std::string_view> keys) {
    for (auto k : keys) {
      auto it = set_at.find(std::string(k));
      if (it != set_at.end()) return it->second;
    }
    return origin;
  };
  auto mpa = [](double pa) { return format_double(pa / 1e6); };
  if (s.sigma_H < s.sigma_h) {
    d.error(where({"confinement.sigma_H", "confinement.sigma_h"}),
            fmt::format("sigma_H ({} MPa) is below sigma_h ({} MPa): sigma_H is the larger "
                        "horizontal stress, on the walls normal to x",
                        mpa(s.sigma_H), mpa(s.sigma_h)));
  }
  const double half = 0.5 * std::min(s.specimen.width, s.specimen.height);
  if (s.borehole_radius >= half) {
    d.error(where({"borehole.radius", "specimen.width", "specimen.height"}),
            fmt::format("borehole.radius ({} m) does not fit in the {} m x {} m specimen",
                        format_double(s.borehole_radius), format_double(s.specimen.width),
                        format_double(s.specimen.height)));
  }
  if (s.inject && s.borehole_radius == 0.0) {
    d.error(where({"injection.enabled", "borehole.radius"}),
            "injection needs a borehole: set borehole.radius > 0 or injection.enabled = false");
  }
  if (s.inject && s.injection.mode == engine::InjectionMode::pressure &&
      s.injection.pressure == 0.0) {
    d.error(where({"injection.mode", "injection.pressure"}),
            "injection.mode = \"pressure\" needs injection.pressure > 0");
  }
  if (s.inject && s.injection.until == engine::InjectionUntil::decided && s.prefractures.empty()) {
    d.error(where({"injection.until", "prefracture.theta"}),
            "injection.until = \"decided\" waits for a pre-fracture's class: add a pre-fracture "
            "or use until = \"duration\"");
  }
  for (std::size_t i = 0; i < s.prefractures.size(); ++i) {
    if (s.prefractures[i].distance >= 0.5 * s.specimen.width) {
      d.error(where({"prefracture.distance", "specimen.width"}),
              fmt::format("prefracture[{}].distance ({} m) puts its centre outside the specimen "
                          "(half-width {} m)",
                          i, format_double(s.prefractures[i].distance),
                          format_double(0.5 * s.specimen.width)));
    }
  }
  if (!s.outputs.snapshot_times.empty() &&
      s.outputs.snapshot_times.back() > s.injection.duration) {
    d.error(where({"outputs.snapshot_times", "injection.duration"}),
            fmt::format("outputs.snapshot_times: {} s is after the end of injection ({} s)",
                        format_double(s.outputs.snapshot_times.back()),
                        format_double(s.injection.duration)));
  }
  const std::string grading = engine::grading_problem(s);
  if (!grading.empty()) {
    d.error(where({"specimen.grading_box_x", "specimen.grading_box_y", "specimen.grading"}), grading);
  }
  const double n = estimated_particle_count(s);
  if (n > static_cast<double>(kMaxParticles) || n < kMinParticles) {
    d.error(where({"specimen.radius_min", "specimen.radius_ratio", "specimen.width",
                   "specimen.height", "specimen.porosity"}),
            fmt::format("the specimen would hold ~{:.0f} disks (allowed {:.0f} to {}); change "
                        "specimen.radius_min or the fidelity",
                        n, kMinParticles, kMaxParticles));
  }
}

}  // namespace fracmap::study::detail
