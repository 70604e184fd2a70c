#include "report/criteria.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/materials.h"

namespace fracmap::report {

namespace {

double rad(double deg) { return deg * std::numbers::pi / 180.0; }

bool close(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(b) + 1e-300; }

// The shipped calibrated set whose micro-parameters the scene uses.
const engine::CalibratedMaterial* match_calibrated(const SceneParams& s) {
  for (const auto& c : engine::calibrated_materials()) {
    if (close(s.bond_tensile_mean, c.micro.bond_tensile_mean) &&
        close(s.contact_modulus, c.micro.contact_modulus)) {
      return &c;
    }
  }
  return nullptr;
}

}  // namespace

// Defaults when the scene's material is not a shipped calibrated set: the
// macro tensile strength is taken as 0.33 x the mean bond tensile strength,
// the ratio the lab/fast calibration measured on the 0.3 m box
// (6.40 MPa / 19.34 MPa, decision 0017; 6.49 / 19.65 before it).
inline constexpr double kMacroOverMicroTensile = 0.33;

CriteriaInputs criteria_inputs(const SceneParams& scene, double alpha, const CriteriaOptions& o) {
  CriteriaInputs in;
  in.mu_f = scene.friction > 0.0 ? scene.friction : 0.5;
  if (o.T0_MPa) {
    in.T0 = *o.T0_MPa;
    in.T0_source = "--T0";
  } else if (const auto* c = match_calibrated(scene)) {
    in.T0 = c->T / 1e6;
    in.T0_source = fmt::format("measured T of calibrated set {}/{}", c->material, c->fidelity);
  } else if (std::isfinite(scene.bond_tensile_mean) && scene.bond_tensile_mean > 0.0) {
    in.T0 = kMacroOverMicroTensile * scene.bond_tensile_mean / 1e6;
    in.T0_source = "estimated as 0.33 x mean bond tensile strength";
  } else {
    in.T0 = 6.4;
    in.T0_source = "default (no material in the scene)";
  }
  // The pre-fracture's bonds are the rock's scaled by alpha, so its
  // cohesion is taken as alpha x (shear/tensile bond strength ratio) x T0.
  double ratio = (std::isfinite(scene.bond_shear_mean) && std::isfinite(scene.bond_tensile_mean) &&
                  scene.bond_tensile_mean > 0.0)
                     ? scene.bond_shear_mean / scene.bond_tensile_mean
                     : 1.0;
  in.cohesion = alpha * ratio * in.T0;
  in.net_pressure = o.net_pressure_MPa.value_or(1.0);
  in.blanton_b = o.blanton_b.value_or(1.0 / (2.0 * in.mu_f));
  return in;
}

double renshaw_pollard_dsigma(const CriteriaInputs& in, double sigma_h) {
  // sigma_H / (T0 + sigma_h) > K  <=>  dsigma > K (T0 + sigma_h) - sigma_h.
  double k = (0.35 + 0.35 / in.mu_f) / 1.06;
  return k * (in.T0 + sigma_h) - sigma_h;
}

std::optional<double> blanton_dsigma(const CriteriaInputs& in, double theta_deg) {
  double t = rad(theta_deg);
  double den = std::cos(2.0 * t) - in.blanton_b * std::sin(2.0 * t);
  if (!(den < 0.0)) return std::nullopt;
  return -in.T0 / den;
}

std::optional<double> wt_opening_dsigma(const CriteriaInputs& in, double theta_deg) {
  double s = std::sin(rad(theta_deg));
  if (!(s * s > 0.0)) return std::nullopt;
  return in.net_pressure / (s * s);
}

// Slip: (dsigma/2) sin 2theta > c + mu_f (dsigma sin^2 theta - p_net)
//   <=> dsigma * sin(theta) (cos theta - mu_f sin theta) > c - mu_f p_net.
std::optional<double> wt_slip_dsigma(const CriteriaInputs& in, double theta_deg) {
  double t = rad(theta_deg);
  double g = std::sin(t) * (std::cos(t) - in.mu_f * std::sin(t));
  double rhs = in.cohesion - in.mu_f * in.net_pressure;
  if (!(g > 0.0) || !(rhs > 0.0)) return std::nullopt;
  return rhs / g;
}

bool wt_slip_everywhere(const CriteriaInputs& in, double theta_deg) {
  double t = rad(theta_deg);
  double g = std::sin(t) * (std::cos(t) - in.mu_f * std::sin(t));
  return g > 0.0 && !(in.cohesion - in.mu_f * in.net_pressure > 0.0);
}

}  // namespace fracmap::report
