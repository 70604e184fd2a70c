#pragma once
// Settings of the analysis that turns a run's cracks and fields into
// seismic events (engine/seismic.h) and interaction classes
// (engine/classify.h). Scene settings (`[analysis]` in a scene or study
// file), with these defaults; they are part of the run id.
#include <cstddef>

namespace fracmap::engine {

struct SeismicSettings {
  // A crack joins an active event when it lies within this many mean
  // particle diameters (mean taken over the world at begin()) of any crack
  // of that event.
  double cluster_diameters = 3.0;
  // m/s, shear-wave speed that sets the event duration; 0: estimated from
  // the material and packing at begin() (estimate_shear_wave_speed).
  double shear_wave_speed = 0.0;
  // Source type from the isotropic part (Feignier & Young 1992): with
  // R = tr(M)/(|tr(M)| + sum of |deviatoric eigenvalues|), in 2D
  // R = iso/(|iso| + dev) with iso = tr(M)/2 and deviatoric eigenvalues
  // +-dev, the event is explosive when R > threshold, implosive when
  // R < -threshold, shear otherwise. R is 0 for a double couple, 1 for a
  // pure expansion and 2/3 for a tensile crack with lambda = mu; their
  // 30 % separates tensile from shear sources.
  double type_threshold = 0.3;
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
  // Dilation (docs/decisions/0016): after arrival, pressure above sigma_n
  // spreading from the intersection along the band by at least
  // max(dilate_front_diameters*d, dilate_front_fraction*L_h) in either
  // direction (the crossing distance: fluid went as far along the band as
  // a crossing must go across), with at least dilate_min_tensile tensile
  // cracks in the band by then.
  double dilate_front_diameters = 3.0;
  double dilate_front_fraction = 0.25;
  std::size_t dilate_min_tensile = 1;
  // Arrest: the injection went on after arrival by arrest_volume_ratio
  // times the volume injected up to arrival; at least arrest_min_shear
  // band shear cracks since arrival (slip over more than one grain
  // contact); the band's pores away from the intersection stayed at or
  // below arrest_pressure_ratio*sigma_n throughout ("well below"), and the
  // borehole held more pressure than they did.
  double arrest_volume_ratio = 0.5;
  std::size_t arrest_min_shear = 2;
  double arrest_pressure_ratio = 0.5;
  // Length bins of the band trace, each bin_diameters*d long.
  double bin_diameters = 2.0;
  // Pressure samples count as in the band within thickness/2 + this*d of
  // its mid-line (domain centres of the pores the band's grains bound).
  double band_margin_diameters = 0.5;
};

struct Analysis {
  SeismicSettings seismic;
  ClassifyThresholds classify;
};

}  // namespace fracmap::engine
