// Specimen genesis: determinism, serialisation, packing figures.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/genesis.h"

namespace fe = fracmap::engine;

namespace {

fe::SpecimenSpec small_spec(std::uint64_t seed) {
  fe::SpecimenSpec s;
  s.width = 0.03;
  s.height = 0.03;
  s.radius_min = 0.5e-3;
  s.seed = seed;
  return s;
}

const fe::Specimen& reference() {
  static const fe::Specimen s = fe::make_specimen(fe::Material{}, small_spec(3));
  return s;
}

}  // namespace

TEST(Genesis, SameInputsGiveSameBytes) {
  fe::Specimen again = fe::make_specimen(fe::Material{}, small_spec(3));
  EXPECT_EQ(fe::to_bytes(reference()), fe::to_bytes(again));
  EXPECT_EQ(fe::specimen_key(fe::Material{}, small_spec(3)),
            fe::specimen_key(fe::Material{}, small_spec(3)));
}

TEST(Genesis, OtherSeedGivesOtherSpecimenAndKey) {
  fe::Specimen other = fe::make_specimen(fe::Material{}, small_spec(4));
  EXPECT_NE(fe::to_bytes(reference()), fe::to_bytes(other));
  EXPECT_NE(fe::specimen_key(fe::Material{}, small_spec(3)),
            fe::specimen_key(fe::Material{}, small_spec(4)));
}

TEST(Genesis, PackingIsDenseBondedAndInsideTheBox) {
  const fe::Specimen& s = reference();
  std::size_t expected = fe::expected_particle_count(small_spec(3));
  EXPECT_GT(s.particle_count(), expected * 85 / 100);
  EXPECT_LE(s.particle_count(), expected);
  EXPECT_GT(s.porosity, 0.12);
  EXPECT_LT(s.porosity, 0.24);
  // Particle-particle contacts only: in a box 30 grains wide the wall
  // contacts of the outer layer are missing from this mean.
  EXPECT_GT(s.mean_coordination, 2.7);
  EXPECT_GT(s.bond_a.size(), s.particle_count() * 3 / 2);  // at least 3 bonds per particle on average
  for (std::size_t i = 0; i < s.particle_count(); ++i) {
    EXPECT_GT(s.x[i], s.walls[fe::kLeft]);
    EXPECT_LT(s.x[i], s.walls[fe::kRight]);
    EXPECT_GE(s.radius[i], 0.5e-3);
    EXPECT_LE(s.radius[i], 1.0e-3 + 1e-12);
  }
  for (std::size_t k = 0; k < s.bond_a.size(); ++k) {
    EXPECT_LT(s.bond_a[k], s.bond_b[k]);
    if (k) {
      EXPECT_TRUE(s.bond_a[k - 1] < s.bond_a[k] ||
                  (s.bond_a[k - 1] == s.bond_a[k] && s.bond_b[k - 1] < s.bond_b[k]));
    }
    EXPECT_GE(s.bond_tensile[k], 0.1 * fe::Material{}.bond_tensile_mean);
  }
}

TEST(Genesis, BytesRoundTripAndCorruptionIsRejected) {
  std::vector<std::uint8_t> bytes = fe::to_bytes(reference());
  fe::Specimen back;
  std::string error;
  ASSERT_TRUE(fe::from_bytes(bytes, back, error)) << error;
  EXPECT_EQ(fe::to_bytes(back), bytes);
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
  EXPECT_FALSE(fe::from_bytes(cut, back, error));
  EXPECT_FALSE(error.empty());
  std::vector<std::uint8_t> bad = bytes;
  bad[0] = 'X';
  EXPECT_FALSE(fe::from_bytes(bad, back, error));
}

TEST(Genesis, WorldFromSpecimenStartsInEquilibrium) {
  fe::WorldSettings ws;
  auto w = fe::make_world(reference(), ws);
  w->run(200);
  EXPECT_TRUE(w->health.ok());
  EXPECT_LT(w->unbalanced_force_ratio(), 0.05);
  EXPECT_TRUE(w->cracks.empty());
  EXPECT_EQ(w->bonds.intact_count(), reference().bond_a.size());
}

TEST(Genesis, BoreholeCutOutRemovesTheCoreAndReequilibrates) {
  fe::WorldSettings ws;
  auto w = fe::make_world(reference(), ws);
  const double cx = 0.015, cy = 0.015, r = 3e-3;
  std::size_t before = w->particles.size(), bonds_before = w->bonds.size();
  std::size_t removed = fe::cut_borehole(*w, cx, cy, r);
  EXPECT_GT(removed, 3u);
  EXPECT_EQ(w->particles.size(), before - removed);
  EXPECT_LT(w->bonds.size(), bonds_before);
  for (std::size_t i = 0; i < w->particles.size(); ++i) {
    double dx = w->particles.x[i] - cx, dy = w->particles.y[i] - cy;
    EXPECT_GE(dx * dx + dy * dy, r * r);
  }
  for (std::size_t k = 0; k < w->bonds.size(); ++k) {
    EXPECT_LT(w->bonds.a[k], w->particles.size());
    EXPECT_LT(w->bonds.b[k], w->particles.size());
  }
  fe::run_to_equilibrium(*w, 1e-3, 1.0, 20000, 100);
  EXPECT_TRUE(w->health.ok());
  EXPECT_LT(w->unbalanced_force_ratio(), 1e-2);
}

// Genesis numbers disks along a Z-order curve. Renumbering a shuffled copy
// gives back every disk and every bond with its strengths, and brings
// bonded neighbours to nearby indices.
TEST(Genesis, SpatialOrderKeepsDisksAndBonds) {
  const fe::Specimen& s = reference();
  const std::size_t n = s.particle_count();
  // A fixed shuffle (multiplicative permutation of 0..n-1).
  std::size_t mult = 7919;
  while (std::gcd(mult, n) != 1) mult += 2;
  std::vector<std::uint32_t> to(n);
  for (std::size_t i = 0; i < n; ++i) to[i] = static_cast<std::uint32_t>((i * mult + 11) % n);
  fe::Specimen shuffled = fe::renumbered(s, to);
  fe::Specimen z = fe::spatially_ordered(shuffled);
  ASSERT_EQ(z.particle_count(), n);
  ASSERT_EQ(z.bond_a.size(), s.bond_a.size());
  using Bond = std::tuple<double, double, double, double, double, double>;
  auto bonds_of = [](const fe::Specimen& sp) {
    std::vector<Bond> out;
    for (std::size_t k = 0; k < sp.bond_a.size(); ++k) {
      std::uint32_t a = sp.bond_a[k], b = sp.bond_b[k];
      // Identified by positions, order-free.
      auto pa = std::make_pair(sp.x[a], sp.y[a]), pb = std::make_pair(sp.x[b], sp.y[b]);
      if (pb < pa) std::swap(pa, pb);
      out.emplace_back(pa.first, pa.second, pb.first, pb.second, sp.bond_tensile[k],
                       sp.bond_shear[k]);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(bonds_of(z), bonds_of(s));
  for (std::size_t k = 0; k < z.bond_a.size(); ++k) {
    EXPECT_LT(z.bond_a[k], z.bond_b[k]);
    if (k > 0) {
      EXPECT_TRUE(z.bond_a[k - 1] < z.bond_a[k] ||
                  (z.bond_a[k - 1] == z.bond_a[k] && z.bond_b[k - 1] < z.bond_b[k]));
    }
  }
  // Mean index distance across bonds, against the disk count.
  auto spread = [](const fe::Specimen& sp) {
    double sum = 0.0;
    for (std::size_t k = 0; k < sp.bond_a.size(); ++k) {
      sum += static_cast<double>(sp.bond_b[k] - sp.bond_a[k]);
    }
    return sum / static_cast<double>(sp.bond_a.size() * sp.particle_count());
  };
  EXPECT_GT(spread(shuffled), 0.2);
  EXPECT_LT(spread(z), 0.1);
  EXPECT_LT(spread(s), 0.1);  // genesis already orders
  EXPECT_EQ(fe::to_bytes(fe::spatially_ordered(s)), fe::to_bytes(s));
}
