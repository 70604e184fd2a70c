#pragma once
// Magnitude-frequency statistics of an event catalogue (the field scene,
// issue 21): the binned table and the Gutenberg-Richter b-value by Aki's
// maximum-likelihood estimate with Utsu's correction for binned magnitudes,
// its uncertainty by Shi and Bolt (1982), and the completeness magnitude by
// maximum curvature. In 2D the magnitudes come from M0 per metre of
// thickness (seismic.h): compare b-values, not absolute magnitudes, with a
// field catalogue.
#include <cstdint>
#include <span>
#include <vector>

namespace fracmap::engine {

struct MagnitudeBin {
  double mw = 0.0;              // -, bin centre
  std::uint32_t count = 0;      // events in [mw - bin/2, mw + bin/2)
  std::uint32_t cumulative = 0; // events at or above the bin's lower edge
};

// Bins of width `bin` covering every magnitude, lowest first; empty input,
// empty table.
std::vector<MagnitudeBin> magnitude_table(std::span<const double> mw, double bin);

// Completeness by maximum curvature: the centre of the most populated bin
// (the lowest such bin on a tie). NaN for an empty catalogue.
double completeness_max_curvature(std::span<const double> mw, double bin);

struct GutenbergRichter {
  double mc = 0.0;              // -, completeness magnitude used (a bin centre)
  std::uint32_t events = 0;     // events at or above mc - bin/2
  double b = 0.0;               // -, log10 N = a - b M
  double b_sigma = 0.0;         // -, one standard error (Shi and Bolt)
  double a = 0.0;               // -, log10 of the events at or above mc
  bool valid = false;           // at least `min_events` events above mc, with spread
};

// b = log10(e) / (mean(M) - (mc - bin/2)) over the events at or above
// mc - bin/2; b_sigma = 2.30 b^2 sqrt(sum (M - mean)^2 / (n (n - 1))).
// mc NaN: completeness_max_curvature. Fewer than min_events: valid false.
GutenbergRichter fit_gutenberg_richter(std::span<const double> mw, double bin, double mc,
                                       std::uint32_t min_events = 50);

}  // namespace fracmap::engine
