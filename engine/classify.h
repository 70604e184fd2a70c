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

struct ClassifyInput {
  std::vector<Crack> cracks;            // every crack of the run (time, position, type, in_band)
  double borehole_x = 0.0, borehole_y = 0.0;  // m, borehole centre
  double borehole_radius = 0.0;         // m, r_bh (0: the path nearest the centre is the fracture)
  PreFracture prefracture;              // theta, distance, half_length, thickness
  double sigma_H = 0.0, sigma_h = 0.0;  // Pa, effective in-situ stresses (compression > 0)
  double particle_diameter = 0.0;       // m, mean particle diameter (the length unit of thresholds)
  double injection_start = -1.0e300;    // s, cracks before this (confinement) are only counted
  std::vector<PressureSample> pressure; // final fluid domains (may be empty)
  // m, shear slip along the pre-fracture if the caller measured it; the
  // classification never needs it (the shear cracks in the band are the
  // slip proxy that is always there).
  std::optional<double> slip;
};

// Thresholds, all in mean particle diameters d or fractions of L_h, so the
// same numbers hold at every resolution and scale. Study parameters.
struct ClassifyThresholds {
  // Cracks closer than this are one path; also "touching" the band or the
  // borehole wall. Default 3 d (the seismic cluster radius): adjacent
  // bonds are ~1 d apart, so a path may skip an unbroken bond or two.
  double link_diameters = 3.0;
  // A far-side path crosses when it reaches beyond the band edge by
  // max(cross_diameters*d, cross_fraction*L_h): several grains, and a
  // quarter of the half-length, so the damage that a dilating or slipping
  // band leaves along its own edges (1-2 d deep) never counts as crossing.
  double cross_diameters = 3.0;
  double cross_fraction = 0.25;
  // Fewest cracks a crossing path must hold beyond the band.
  std::size_t cross_min_cracks = 3;
  // Roots (far-side cracks within the link distance of the band edge) of
  // crossing paths more than this far apart along the band are distinct
  // strands: 4 d, more than the link distance.
  double strand_separation_diameters = 4.0;
  // Offset crossing when the re-initiation point lies farther along the
  // band than max(offset_diameters*d, offset_fraction*L_h) from where a
  // straight path parallel to sigma_H (x) from the arrival point would
  // leave the band.
  double offset_diameters = 3.0;
  double offset_fraction = 0.1;
  // Dilation: pressure above sigma_n over at least this fraction of the
  // length, and at least dilate_min_tensile tensile cracks in the band.
  double dilate_fraction = 0.5;
  std::size_t dilate_min_tensile = 1;
  // Length bins for the pressurised fraction, each bin_diameters*d long.
  double bin_diameters = 2.0;
  // Pressure samples count as in the band within thickness/2 + this*d of
  // its mid-line (domain centres of the pores the band's grains bound).
  double band_margin_diameters = 0.5;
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
  double pressurised_fraction = 0.0; // -, of the length bins with pressure > sigma_n
  double fluid_volume = 0.0;         // m^3 per metre, pore volume of the samples in the band
  double max_band_pressure = 0.0;    // Pa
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
// dilate if the pressurised fraction and the band tensile cracks meet
// their thresholds (fluid may arrive through the band without a crack path
// touching it); else arrest if it reached; else not_reached. time_reached is the time of the first crack of the
// hydraulic fracture outside the band within the link distance of its
// near edge (|along| <= L_h + link); when the path enters the band
// directly, the first band crack on it.
PrefractureOutcome classify(const ClassifyInput& input, const ClassifyThresholds& thresholds = {});

}  // namespace fracmap::engine
