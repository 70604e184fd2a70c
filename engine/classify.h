#pragma once
// Interaction classification of one pre-fracture (PHYSICS.md 4): cross
// (single, multiple or offset), dilate, arrest or not_reached, from the
// final crack and pressure fields of a run. A pure function of stored
// fields and thresholds, so a stored run can be reclassified without
// re-simulating. Every metric behind the decision is returned.
//
// Geometry: the pre-fracture centre P lies at `distance` along +x from the
// borehole; `along` is the coordinate along u = (cos theta, sin theta)
// from P, `across` the one along n = (-sin theta, cos theta). The band is
// |across| <= thickness/2, |along| <= half_length. The near side is the
// borehole's side of the band, the far side the other one, within the
// band's length (its shadow).
//
// Fracture paths are chains of cracks: two cracks closer than the link
// distance (link_diameters mean particle diameters) belong to one path.
// The hydraulic fracture is the set of paths with a crack within the link
// distance of the borehole wall.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "engine/analysis.h"
#include "engine/bonds.h"
#include "engine/scene.h"

namespace fracmap::engine {

enum class InteractionClass : std::uint8_t { cross = 0, dilate = 1, arrest = 2, not_reached = 3 };
enum class CrossSubtype : std::uint8_t { none = 0, single = 1, multiple = 2, offset = 3 };

std::string_view to_string(InteractionClass c);
std::string_view to_string(CrossSubtype s);

// One fluid domain of the final pressure field.
struct PressureSample {
  double x = 0.0, y = 0.0;  // m, domain centre
  double pressure = 0.0;    // Pa
  double volume = 0.0;      // m^3 per metre of thickness
};

// A whole pore-pressure field of the run at one time.
struct PressureField {
  double time = 0.0;                    // s since injection start
  std::vector<PressureSample> samples;  // every fluid domain
};

// The pre-fracture's pressure along its length in one field: the band is
// cut into length bins (bin_diameters*d long); a bin's pressure is the
// volume-weighted mean of the samples in it, within thickness/2 +
// band_margin_diameters*d of the mid-line.
struct BandPressure {
  double pressurised_fraction = 0.0; // -, of the bins with pressure > sigma_n
  double fluid_volume = 0.0;         // m^3 per metre, pore volume of the samples in the band
  double max_pressure = 0.0;         // Pa
};
BandPressure band_pressure(const std::vector<PressureSample>& field, const PreFracture& pf,
                           double borehole_x, double borehole_y, double normal_stress,
                           double particle_diameter, const ClassifyThresholds& thresholds);

// sigma_n = sigma_h + dsigma*sin^2(theta) on a pre-fracture at theta.
double normal_stress_on(const PreFracture& pf, double sigma_H, double sigma_h);

struct ClassifyInput {
  std::vector<Crack> cracks;            // every crack of the run (time, position, type, in_band)
  double borehole_x = 0.0, borehole_y = 0.0;  // m, borehole centre
  double borehole_radius = 0.0;         // m, r_bh (0: the path nearest the centre is the fracture)
  PreFracture prefracture;              // theta, distance, half_length, thickness
  double sigma_H = 0.0, sigma_h = 0.0;  // Pa, effective in-situ stresses (compression > 0)
  double particle_diameter = 0.0;       // m, mean particle diameter (the length unit of thresholds)
  double injection_start = -1.0e300;    // s, cracks before this (confinement) are only counted
  std::vector<PressureSample> pressure; // final fluid domains (may be empty)
  double final_time = 0.0;              // s since injection start, of `pressure`
  // Fields recorded during the run (the simulation keeps, per pre-fracture,
  // the one where its pressurised fraction peaked): dilation is judged on
  // the most pressurised of these and the final field, because a fracture
  // that later grows past the pre-fracture drains it again.
  std::vector<PressureField> fields_during;
  // m, shear slip along the pre-fracture if the caller measured it; the
  // classification never needs it (the shear cracks in the band are the
  // slip proxy that is always there).
  std::optional<double> slip;
};

struct PrefractureMetrics {
  // Far side: cracks outside the band beyond its far edge.
  // Far side: cracks outside the band beyond its far edge and within its
  // shadow (|along| <= L_h).
  std::size_t far_cracks = 0;        // far-side cracks on paths rooted at the band
  double far_reach = 0.0;            // m, deepest of them beyond the band edge
  std::size_t crossing_cracks = 0;   // of those, on crossing paths
  std::size_t strands = 0;           // distinct crossing strands
  std::optional<double> offset;      // m, see ClassifyThresholds (crossings only)
  std::optional<double> arrival_along;       // m, where the fracture reached the band
  std::optional<double> reinitiation_along;  // m, root of the first crossing strand
  // Hydraulic-fracture cracks past either end of the band (|along| > L_h)
  // on its far side: the fracture went along and out of the pre-fracture's
  // tip, or round it, not through it. Never a crossing.
  std::size_t tip_cracks = 0;
  // Arrival.
  bool reached = false;              // the hydraulic fracture touches the band
  std::optional<double> time_reached;// s since injection start, see classify()
  // Fluid.
  double normal_stress = 0.0;        // Pa, sigma_n = sigma_h + dsigma*sin^2(theta)
  double shear_stress = 0.0;         // Pa, (dsigma/2)*sin(2 theta)
  // Of the length bins with pressure > sigma_n, in the most pressurised
  // field (fields_during and the final one; the earliest on a tie).
  double pressurised_fraction = 0.0; // -
  std::optional<double> pressurised_time;  // s since injection start, of that field
  double final_pressurised_fraction = 0.0; // -, the same in the final field
  double fluid_volume = 0.0;         // m^3 per metre, pore volume of the band's samples, final field
  double max_band_pressure = 0.0;    // Pa, highest band pressure in any field
  // Band cracks (since injection start).
  std::size_t band_tensile = 0, band_shear = 0;
  double band_shear_length = 0.0;    // m, summed size of the shear cracks: the slip proxy
  std::optional<double> slip;        // m, copied from the input when given
  std::size_t cracks_before_injection = 0;
  std::size_t hydraulic_cracks = 0;  // cracks on the hydraulic fracture's paths
};

struct PrefractureOutcome {
  InteractionClass cls = InteractionClass::not_reached;
  CrossSubtype subtype = CrossSubtype::none;
  PrefractureMetrics metrics;
};

// Decision, in order: cross if the hydraulic fracture reached the band and
// a far-side path rooted at the band edge reaches the crossing distance
// with enough cracks, all within the band's shadow (|along| <= L_h); else
// dilate if the pressurised fraction (at its peak over the stored fields)
// and the band tensile cracks meet their thresholds (fluid may arrive through the band without a crack path
// touching it); else arrest if it reached; else not_reached. time_reached is the time of the first crack of the
// hydraulic fracture outside the band within the link distance of its
// near edge (|along| <= L_h + link); when the path enters the band
// directly, the first band crack on it.
PrefractureOutcome classify(const ClassifyInput& input, const ClassifyThresholds& thresholds = {});

}  // namespace fracmap::engine
