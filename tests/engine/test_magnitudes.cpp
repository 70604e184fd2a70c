// Magnitude-frequency statistics (engine/magnitudes.h): the b-value fit
// recovers the b of synthetic Gutenberg-Richter catalogues, binned as a
// catalogue is, within its own standard error; maximum curvature finds the
// completeness of a catalogue thinned below it.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/magnitudes.h"
#include "engine/random.h"

namespace fe = fracmap::engine;

namespace {

// n magnitudes above the lower edge `edge`, exponential with slope b (log10
// N = a - b M), binned to centres of width `bin`; below `complete_above`
// each event is kept with a probability falling linearly to 0 at 0.3 below
// it (an incomplete catalogue; with b = 1 the thinning outpaces the growth of
// the counts, so the binned mode is the completeness bin).
std::vector<double> catalogue(double b, std::size_t n, double edge, double bin, std::uint64_t seed,
                              double complete_above = -1e9) {
  const fe::CounterRng rng(seed, 7);
  std::vector<double> mw;
  const double beta = b * std::log(10.0);
  for (std::uint64_t k = 0; mw.size() < n; ++k) {
    const double m = edge - std::log(1.0 - rng.uniform(2 * k)) / beta;
    if (m < complete_above && rng.uniform(2 * k + 1) > 1.0 - (complete_above - m) / 0.3) continue;
    mw.push_back(std::round(m / bin) * bin);
  }
  return mw;
}

}  // namespace

TEST(Magnitudes, FitRecoversTheBValueOfASyntheticCatalogue) {
  for (double b : {0.8, 1.0, 1.5}) {
    const std::vector<double> mw = catalogue(b, 5000, 0.95, 0.1, 11);
    const fe::GutenbergRichter g = fe::fit_gutenberg_richter(mw, 0.1, 1.0);
    ASSERT_TRUE(g.valid);
    EXPECT_EQ(g.events, 5000u);
    EXPECT_NEAR(g.b, b, 3.0 * g.b_sigma) << "b " << b << " sigma " << g.b_sigma;
    // Shi and Bolt: about b / sqrt(n).
    EXPECT_NEAR(g.b_sigma, b / std::sqrt(5000.0), 0.2 * b / std::sqrt(5000.0));
    EXPECT_NEAR(g.a, std::log10(5000.0), 1e-12);
  }
}

TEST(Magnitudes, CompletenessByMaximumCurvature) {
  // Complete above 1.0; thinned below it: the mode of the binned counts is 1.0.
  const std::vector<double> mw = catalogue(1.0, 20000, -0.05, 0.1, 5, 1.0);
  EXPECT_NEAR(fe::completeness_max_curvature(mw, 0.1), 1.0, 1e-9);
  const fe::GutenbergRichter g = fe::fit_gutenberg_richter(mw, 0.1, std::nan(""));
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.mc, 1.0, 1e-9);
  EXPECT_NEAR(g.b, 1.0, 3.0 * g.b_sigma);
}

TEST(Magnitudes, TableCountsAndCumulates) {
  const std::vector<double> mw = {-0.93, -0.9, -0.51, 0.0, 0.04, 1.15};
  const std::vector<fe::MagnitudeBin> t = fe::magnitude_table(mw, 0.5);
  ASSERT_EQ(t.size(), 5u);  // centres -1.0, -0.5, 0.0, 0.5, 1.0
  EXPECT_NEAR(t[0].mw, -1.0, 1e-12);
  EXPECT_EQ(t[0].count, 2u);
  EXPECT_EQ(t[1].count, 1u);
  EXPECT_EQ(t[2].count, 2u);
  EXPECT_EQ(t[3].count, 0u);
  EXPECT_EQ(t[4].count, 1u);
  EXPECT_EQ(t[0].cumulative, 6u);
  EXPECT_EQ(t[4].cumulative, 1u);
  EXPECT_TRUE(fe::magnitude_table({}, 0.1).empty());
  EXPECT_FALSE(fe::fit_gutenberg_richter(mw, 0.1, std::nan("")).valid);  // too few events
}
