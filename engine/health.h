#pragma once
// Numerical health: problems are counted, and the first fatal one stops
// the run with a status naming its cause and step. Nothing is thrown.
#include <cstdint>
#include <string_view>

namespace fracmap::engine {

enum class RunStatus : std::uint8_t {
  ok = 0,
  non_finite,               // a position, velocity or force became NaN or infinite
  excessive_overlap,        // two disks overlap by more than half the smaller radius
  timestep_above_critical,  // the step in use exceeds the critical step
  energy_drift,             // energy balance error above its limit
  fluid_unstable,           // pressure update diverged (fluid issue)
  interrupted,              // stopped from outside
  // Physically absurd runs (docs/decisions/0022): the numbers stay finite
  // but no longer describe a rock; appended, so stored values keep meaning.
  overpressure,             // borehole pressure > kOverpressureFactor x (max confining stress + bond tensile mean)
  specimen_disintegrated,   // more than kDisintegratedFraction of the bonds broken
  step_budget_exceeded,     // more steps than SimulationControl::max_steps
};

// The bounds of the absurd-run checks. Breakdown is at most about
// 3 sigma_max + T (Hubbert-Willis), and a hydraulic fracture breaks a few
// percent of the bonds.
inline constexpr double kOverpressureFactor = 20.0;
inline constexpr double kDisintegratedFraction = 0.9;
inline constexpr std::uint64_t kDefaultStepBudget = 200'000'000;

inline std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::non_finite: return "non_finite";
    case RunStatus::excessive_overlap: return "excessive_overlap";
    case RunStatus::timestep_above_critical: return "timestep_above_critical";
    case RunStatus::energy_drift: return "energy_drift";
    case RunStatus::fluid_unstable: return "fluid_unstable";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::overpressure: return "overpressure";
    case RunStatus::specimen_disintegrated: return "specimen_disintegrated";
    case RunStatus::step_budget_exceeded: return "step_budget_exceeded";
  }
  return "unknown";
}

struct Health {
  std::uint64_t non_finite = 0;         // particles found non-finite
  std::uint64_t excessive_overlap = 0;  // contacts found over the overlap limit
  std::uint64_t timestep_violations = 0;
  std::uint64_t energy_warnings = 0;    // balance checks above the warning limit
  double max_overlap_ratio = 0.0;       // -, largest overlap / smaller radius seen
  double max_energy_error = 0.0;        // -, largest relative balance error seen
  RunStatus status = RunStatus::ok;     // first fatal problem
  std::uint64_t failed_step = 0;        // step at which it happened
  double failed_value = 0.0;            // the offending figure (ratio, dt, ...)

  bool ok() const { return status == RunStatus::ok; }
  void fail(RunStatus s, std::uint64_t step, double value) {
    if (status != RunStatus::ok) return;
    status = s;
    failed_step = step;
    failed_value = value;
  }
};

}  // namespace fracmap::engine
