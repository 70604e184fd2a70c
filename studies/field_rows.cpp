#include "studies/field_rows.h"

#include <algorithm>
#include <cmath>

#include "engine/field_metrics.h"

namespace fracmap::study {

std::optional<db::FieldRecord> field_record(const engine::Scene& scene, const engine::SimulationResult& r,
                                            double bx, double by) {
  if (!scene.inject || scene.prefractures.empty() || r.outcomes.empty()) return std::nullopt;
  const engine::FieldMetrics m = engine::field_metrics(scene, r, bx, by);
  db::FieldRecord f;
  f.fault_class = std::string(engine::to_string(r.outcomes.front().cls));
  f.events = m.events;
  f.events_shear = m.shear;
  f.events_explosive = m.explosive;
  f.events_implosive = m.implosive;
  f.events_with_mw = std::count_if(r.events.begin(), r.events.end(),
                                   [](const engine::SeismicEvent& e) { return std::isfinite(e.mw); });
  f.shear_share = m.shear_share;
  if (f.events_with_mw > 0) {
    f.mw_min = m.mw_min;
    f.mw_max = m.mw_max;
  }
  const engine::GutenbergRichter& gr = m.gutenberg_richter;
  if (gr.events > 0) f.b_mc = gr.mc;
  f.b_events = gr.events;
  if (gr.valid) {
    f.b_value = gr.b;
    f.b_sigma = gr.b_sigma;
    f.b_a = gr.a;
  }
  f.max_pressure_Pa = r.max_pressure;
  f.injected_volume_m3 = r.injected_volume;
  f.injection_start_s = r.injection_start;
  f.half_length_cracks_m = m.half_length_cracks;
  f.half_length_events_m = m.half_length_events;
  f.half_length_fluid_m = m.half_length_fluid;
  f.events_beyond_fault = m.events_beyond_fault;
  f.fault_fluid_m3 = m.leakage.fault_fluid;
  f.beyond_fault_fluid_m3 = m.leakage.beyond_fluid;
  f.leaked_fluid_m3 = m.leakage.leaked_fluid;
  f.leaked_share = m.leakage.leaked_share;
  f.magnitudes.reserve(m.magnitudes.size());
  for (const engine::MagnitudeBin& b : m.magnitudes) f.magnitudes.push_back({b.mw, b.count, b.cumulative});
  return f;
}

}  // namespace fracmap::study
