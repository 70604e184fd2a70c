#include "engine/magnitudes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fracmap::engine {

namespace {

// Index of the bin holding m in a table starting at lo (bin centres lo + k bin).
std::size_t bin_index(double m, double lo, double bin) {
  return static_cast<std::size_t>(std::floor((m - lo) / bin + 0.5));
}

}  // namespace

std::vector<MagnitudeBin> magnitude_table(std::span<const double> mw, double bin) {
  std::vector<MagnitudeBin> table;
  if (mw.empty() || !(bin > 0.0)) return table;
  const auto [lo_it, hi_it] = std::minmax_element(mw.begin(), mw.end());
  const double lo = std::round(*lo_it / bin) * bin;  // centre of the lowest bin
  const std::size_t n = bin_index(*hi_it, lo, bin) + 1;
  table.resize(n);
  // Centres as index / (1 / bin): for a bin of 0.1 the double nearest each
  // decimal (0.3, not 0.30000000000000004 from lo + k bin), so a stored
  // table reads as written.
  const double first = std::round(*lo_it / bin), per_unit = 1.0 / bin;
  for (std::size_t k = 0; k < n; ++k) table[k].mw = (first + static_cast<double>(k)) / per_unit;
  for (double m : mw) ++table[std::min(n - 1, bin_index(m, lo, bin))].count;
  std::uint32_t above = 0;
  for (std::size_t k = n; k-- > 0;) {
    above += table[k].count;
    table[k].cumulative = above;
  }
  return table;
}

double completeness_max_curvature(std::span<const double> mw, double bin) {
  const std::vector<MagnitudeBin> table = magnitude_table(mw, bin);
  if (table.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto best = std::max_element(table.begin(), table.end(),
                                     [](const MagnitudeBin& a, const MagnitudeBin& b) { return a.count < b.count; });
  return best->mw;
}

GutenbergRichter fit_gutenberg_richter(std::span<const double> mw, double bin, double mc,
                                       std::uint32_t min_events) {
  GutenbergRichter g;
  if (std::isnan(mc)) mc = completeness_max_curvature(mw, bin);
  if (std::isnan(mc)) return g;
  g.mc = mc;
  const double edge = mc - 0.5 * bin;
  double sum = 0.0;
  for (double m : mw) {
    if (m < edge) continue;
    sum += m;
    ++g.events;
  }
  if (g.events < std::max<std::uint32_t>(min_events, 2)) return g;
  const double n = g.events;
  const double mean = sum / n;
  double ss = 0.0;
  for (double m : mw) {
    if (m >= edge) ss += (m - mean) * (m - mean);
  }
  if (!(mean > edge)) return g;
  g.b = std::numbers::log10e / (mean - edge);
  g.b_sigma = 2.30 * g.b * g.b * std::sqrt(ss / (n * (n - 1.0)));
  g.a = std::log10(n);
  g.valid = std::isfinite(g.b) && std::isfinite(g.b_sigma);
  return g;
}

}  // namespace fracmap::engine
