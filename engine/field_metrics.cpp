#include "engine/field_metrics.h"

#include <algorithm>
#include <cmath>

#include "engine/prefracture.h"

namespace fracmap::engine {

namespace {

// +1: in the fault band's region; -1: past it, away from the borehole; 0: elsewhere.
int leakage_region(const PreFracture& fault, double bx, double by, double borehole_side, double x,
                   double y) {
  const BandPoint b = band_point(fault, bx, by, x, y);
  const double half = 0.5 * fault.thickness;
  if (std::fabs(b.along) <= fault.half_length && std::fabs(b.across) <= half) return 1;
  if (b.across * borehole_side < 0.0 && std::fabs(b.across) > half) return -1;
  return 0;
}

}  // namespace

FaultLeakage fault_leakage(const PreFracture& fault, double bx, double by,
                           const std::vector<PressureSample>& initial,
                           const std::vector<PressureSample>& final, double injected_volume) {
  FaultLeakage out;
  const double side = band_point(fault, bx, by, bx, by).across;
  // Signed sums over each region: + the end's content, - the start's.
  auto add = [&](const std::vector<PressureSample>& field, double sign) {
    for (const PressureSample& p : field) {
      const int region = leakage_region(fault, bx, by, side, p.x, p.y);
      if (region > 0) out.fault_fluid += sign * p.fluid;
      if (region < 0) out.beyond_fluid += sign * p.fluid;
    }
  };
  add(final, 1.0);
  add(initial, -1.0);
  out.leaked_fluid = out.fault_fluid + out.beyond_fluid;
  if (injected_volume > 0.0) out.leaked_share = out.leaked_fluid / injected_volume;
  return out;
}

FieldMetrics field_metrics(const Scene& scene, const SimulationResult& r, double bx, double by) {
  FieldMetrics m;
  std::vector<double> mw;
  const PreFracture* fault = scene.prefractures.empty() ? nullptr : &scene.prefractures.front();
  const double borehole_side = fault ? band_point(*fault, bx, by, bx, by).across : 0.0;
  for (const SeismicEvent& e : r.events) {
    ++m.events;
    if (e.type == SourceType::shear) ++m.shear;
    if (e.type == SourceType::explosive) ++m.explosive;
    if (e.type == SourceType::implosive) ++m.implosive;
    if (std::isfinite(e.mw)) mw.push_back(e.mw);
    m.half_length_events = std::max(m.half_length_events, std::fabs(e.x - bx));
    if (fault) {
      const double a = band_point(*fault, bx, by, e.x, e.y).across;
      if (a * borehole_side < 0.0 && std::fabs(a) > 0.5 * fault->thickness) ++m.events_beyond_fault;
    }
  }
  if (m.events > 0) m.shear_share = static_cast<double>(m.shear) / m.events;
  if (!mw.empty()) {
    const auto [lo, hi] = std::minmax_element(mw.begin(), mw.end());
    m.mw_min = *lo;
    m.mw_max = *hi;
  }
  m.magnitudes = magnitude_table(mw, kMagnitudeBin);
  m.gutenberg_richter = fit_gutenberg_richter(mw, kMagnitudeBin, std::nan(""));
  for (const Crack& c : r.cracks) {
    // Injection's cracks only: confinement may break bonds at the walls.
    if (!c.in_band && c.time >= r.injection_start) {
      m.half_length_cracks = std::max(m.half_length_cracks, std::fabs(c.x - bx));
    }
  }
  for (const PressureSample& p : r.final_pressure) {
    if (p.pressure > scene.sigma_h) m.half_length_fluid = std::max(m.half_length_fluid, std::fabs(p.x - bx));
  }
  if (fault && !r.final_pressure.empty() && !r.initial_pressure.empty()) {
    m.leakage = fault_leakage(*fault, bx, by, r.initial_pressure, r.final_pressure, r.injected_volume);
  }
  return m;
}

}  // namespace fracmap::engine
