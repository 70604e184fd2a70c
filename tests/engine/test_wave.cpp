// P-wave speed across a bonded specimen against sqrt(M/rho) from the
// specimen's own measured E and nu (2D uniaxial strain: M = E/(1-nu^2)).
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/labtest.h"
#include "tests/engine/wave_rig.h"

namespace fe = fracmap::engine;

TEST(Wave, PWaveSpeedMatchesMeasuredModulus) {
  fe::Material m;
  m.contact_modulus = 6e9;
  m.bond_modulus = 6e9;
  m.stiffness_ratio = m.bond_stiffness_ratio = 2.0;
  fe::SpecimenSpec spec;
  spec.width = 0.02;
  spec.height = 0.1;
  spec.radius_min = 0.5e-3;
  spec.seed = 11;
  fe::Specimen s = fe::make_specimen(m, spec);

  fe::LabOptions lab;
  lab.elastic_strain = 3e-4;
  fe::UniaxialResult u = fe::uniaxial_test(s, lab);
  ASSERT_GT(u.youngs_modulus, 0.0);
  const double modulus = u.youngs_modulus / (1.0 - u.poisson_ratio * u.poisson_ratio);
  const double rho = m.density * (1.0 - s.porosity);
  const double expected = std::sqrt(modulus / rho);

  // Lateral walls fixed (uniaxial strain). The specimen is first brought to
  // rest with damping, then the bottom platen gives a smooth velocity pulse
  // without damping; arrival = first crossing of half its peak by the mean
  // velocity of a sensor band.
  auto w = fe::test::elastic_world_at_rest(s);
  const double y0 = s.walls[fe::kBottom], height = s.walls[fe::kTop] - y0;
  const double sensors[2] = {y0 + 0.3 * height, y0 + 0.7 * height};
  const double band = 2.0 * w->max_radius();
  std::vector<std::uint32_t> members[2];
  for (std::size_t i = 0; i < w->particles.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      if (std::fabs(w->particles.y[i] - sensors[k]) < band) {
        members[k].push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  w->walls.mode[fe::kBottom] = fe::WallMode::velocity;
  w->step();
  const double dt = w->dt;
  const double v0 = 0.05;                         // m/s, pulse peak
  const double pulse = 0.25 * height / expected;  // s, rise and fall
  const double start = w->time;
  std::vector<double> times, trace[2];
  // Until the pulse has passed the far sensor, before the top reflection returns.
  while (w->time - start < (0.7 + 0.5) * height / expected + pulse) {
    double tau = w->time - start;
    double v = tau < pulse ? v0 * std::sin(M_PI * tau / pulse) : 0.0;
    w->walls.set_inward_velocity(fe::kBottom, v);
    w->step();
    times.push_back(w->time - start);
    for (int k = 0; k < 2; ++k) {
      double mean = 0.0;
      for (std::uint32_t i : members[k]) mean += w->particles.vy[i];
      trace[k].push_back(mean / static_cast<double>(members[k].size()));
    }
  }
  double arrival[2] = {-1.0, -1.0};
  for (int k = 0; k < 2; ++k) {
    double peak = *std::max_element(trace[k].begin(), trace[k].end());
    ASSERT_GT(peak, 0.3 * v0);
    for (std::size_t n = 0; n < times.size(); ++n) {
      if (trace[k][n] >= 0.5 * peak) {
        arrival[k] = times[n];
        break;
      }
    }
  }
  ASSERT_TRUE(w->health.ok());
  ASSERT_GT(arrival[0], 0.0);
  ASSERT_GT(arrival[1], arrival[0]);
  const double measured = (sensors[1] - sensors[0]) / (arrival[1] - arrival[0]);
  RecordProperty("measured_over_expected", std::to_string(measured / expected));
  EXPECT_NEAR(measured / expected, 1.0, 0.10)
      << "measured " << measured << " m/s, expected " << expected << " m/s (E " << u.youngs_modulus
      << ", nu " << u.poisson_ratio << ", dt " << dt << ")";
}
