#pragma once
// The analytic interaction criteria of PHYSICS.md section 6, as dsigma
// boundaries (MPa) on the map, for one panel's inputs. The assumptions are
// recorded in docs/decisions/0006-report-and-snapshots.md and printed in
// the report beside each panel.
#include <optional>
#include <string>
#include <vector>

#include "report/data.h"

namespace fracmap::report {

// Inputs; stresses in MPa.
struct CriteriaInputs {
  double T0 = 0.0;          // macro tensile strength of the rock
  std::string T0_source;    // where T0 came from (calibrated set, option, estimate)
  double mu_f = 0.5;        // friction of the pre-fracture
  double cohesion = 0.0;    // of the pre-fracture
  double net_pressure = 1.0;// p - sigma_h of the fluid that reaches the pre-fracture
  double blanton_b = 1.0;   // Blanton's interface parameter
};

// Options a user may set; unset values are derived (see criteria.cpp).
struct CriteriaOptions {
  std::optional<double> T0_MPa;
  std::optional<double> net_pressure_MPa;
  std::optional<double> blanton_b;
};

// T0, mu_f and cohesion from the scene (material) of a run with this alpha.
CriteriaInputs criteria_inputs(const SceneParams& scene, double alpha, const CriteriaOptions& o);

// Renshaw-Pollard (90 deg): the smallest dsigma that crosses, for sigma_h.
double renshaw_pollard_dsigma(const CriteriaInputs& in, double sigma_h);
// Blanton: crossing dsigma at theta (deg); nullopt where the denominator
// cos 2theta - b sin 2theta is not negative (no crossing at any dsigma).
std::optional<double> blanton_dsigma(const CriteriaInputs& in, double theta_deg);
// Warpinski-Teufel, pre-fracture opens (dilates) below this dsigma:
// p = sigma_h + p_net > sigma_n = sigma_h + dsigma sin^2 theta.
std::optional<double> wt_opening_dsigma(const CriteriaInputs& in, double theta_deg);
// Warpinski-Teufel, pre-fracture slips above this dsigma:
// |tau| > c + mu_f (sigma_n - p) with the same p; nullopt where it never
// slips (theta >= atan(1/mu_f)) or slips at every dsigma >= 0 (then
// wt_slip_everywhere is true).
std::optional<double> wt_slip_dsigma(const CriteriaInputs& in, double theta_deg);
bool wt_slip_everywhere(const CriteriaInputs& in, double theta_deg);

}  // namespace fracmap::report
