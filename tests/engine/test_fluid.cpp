// Fluid network: 1D diffusion against the analytic solution, Darcy
// permeability, mass balance through fracturing, stability at the extremes.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/labtest.h"
#include "engine/materials.h"
#include "engine/parallel.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

// Two rows of touching, bonded disks: a 1D chain of square domains.
void ladder(fe::World& w, int n, double r) {
  for (int i = 0; i < n; ++i) {
    w.particles.add(2.0 * r * i, 0.0, r);
    w.particles.add(2.0 * r * i, 2.0 * r, r);
  }
  w.update_masses();
  w.walls.active = {0, 0, 0, 0};
  w.configure_walls();
  double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    auto b = static_cast<std::uint32_t>(2 * i), t = b + 1;
    w.add_bond(b, t, inf, inf);
    if (i + 1 < n) {
      w.add_bond(b, b + 2, inf, inf);
      w.add_bond(t, t + 2, inf, inf);
    }
  }
  for (auto& f : w.particles.fixed) f = 1;
}

// Analytic: semi-infinite chain held at P0 at x = 0 from t = 0.
double erfc_profile(double p0, double x, double diffusivity, double t) {
  return p0 * std::erfc(x / (2.0 * std::sqrt(diffusivity * t)));
}

void diffusion_case(double dt_over_limit) {
  fe::Material m;
  fe::WorldSettings ws;
  ws.damping = 0.0;
  fe::World w(m, ws);
  const int n = 80;
  const double r = 1e-3;
  ladder(w, n, r);
  w.step();  // contacts and bonds in place
  w.clear_topology_changed();
  fe::FluidNetwork net;
  net.params.viscosity = 1e-3;
  net.params.bulk_modulus = 2e9;
  net.params.aperture_force = 1.0;  // no contact force: w = w0 everywhere
  build_fluid_network(w, 1e-15, net);
  ASSERT_EQ(net.domain_count(), static_cast<std::size_t>(n - 1));
  // Domains in x order; hold the first at P0.
  std::vector<std::size_t> order(net.domain_count());
  for (std::size_t d = 0; d < order.size(); ++d) order[d] = d;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return net.cx[a] < net.cx[b]; });
  const double p0 = 1e6;
  net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
  net.held[order[0]] = p0;
  // Diffusivity of the chain: D = K_f C a^2 / V (a = domain spacing).
  double c = net.pipe_conductance[0];
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] >= 0) c = net.pipe_conductance[k];
  }
  const double a = 2.0 * r, v = net.volume[order[1]];
  const double diff = net.params.bulk_modulus * c * a * a / v;
  const double limit = v / (2.0 * net.params.bulk_modulus * c);
  const double dt = dt_over_limit * limit;
  // Run until the front (P = P0/2) has travelled ~15 domains.
  const double t_end = std::pow(15.0 * a / (2.0 * 0.4769), 2) / diff;
  double t = 0.0;
  while (t < t_end) {
    ASSERT_TRUE(fe::fluid_step(w, net, dt));
    t += dt;
  }
  if (dt_over_limit > 64.0) {
    EXPECT_GT(net.implicit_steps, 0u);
  } else {
    EXPECT_EQ(net.implicit_steps, 0u);
  }
  double worst = 0.0;
  for (std::size_t i = 1; i < 40; ++i) {
    double x = static_cast<double>(i) * a;
    double want = erfc_profile(p0, x, diff, t);
    worst = std::max(worst, std::fabs(net.pressure[order[i]] - want) / p0);
  }
  EXPECT_LT(worst, 0.05) << "largest deviation from erfc, as a fraction of P0";
  EXPECT_LT(net.mass_balance_error(), 1e-9);
}

const fe::CalibratedMaterial& lab() { return *fe::find_calibrated("lab", "fast"); }

fe::Specimen specimen(double side, double rmin, std::uint64_t seed) {
  fe::SpecimenSpec s;
  s.width = s.height = side;
  s.radius_min = rmin;
  s.seed = seed;
  return fe::make_specimen(lab().micro, s);
}

// Grains fixed and settled, and a water network (1 mPa s, 2 GPa) of uniform
// apertures (F0 huge: the geometry alone) still to be built on them.
fe::FluidNetwork frozen_water_network(fe::World& w) {
  for (auto& f : w.particles.fixed) f = 1;
  w.step();
  w.clear_topology_changed();
  fe::FluidNetwork net;
  net.params.viscosity = 1e-3;
  net.params.bulk_modulus = 2e9;
  net.params.aperture_force = 1e300;
  return net;
}

}  // namespace

TEST(Fluid, OneDimensionalDiffusionMatchesErfcExplicit) { diffusion_case(0.5); }

TEST(Fluid, OneDimensionalDiffusionMatchesErfcImplicit) { diffusion_case(200.0); }

TEST(Fluid, DarcyPermeabilityMatchesPipeSum) {
  fe::Specimen sp = specimen(0.03, 0.5e-3, 5);
  fe::WorldSettings ws;
  auto w = fe::make_world(sp, ws);
  fe::FluidNetwork net = frozen_water_network(*w);
  build_fluid_network(*w, 1e-15, net);
  // Held bands at the left and right faces, steady state by implicit steps
  // (engine/labtest.h, shared with the permeability test).
  double measured = fe::darcy_permeability(*w, net, true);
  double predicted = net.network_permeability(*w, true);
  RecordProperty("measured_over_pipe_sum", std::to_string(measured / predicted));
  EXPECT_NEAR(measured / predicted, 1.0, 0.05)
      << "measured " << measured << " m^2, pipe sum " << predicted << " m^2";
}

namespace {

// A borehole in a small bonded specimen, injected fast: within ~1e4 steps
// it breaks down, and the fracture grows through several network rebuilds.
struct Injected {
  std::unique_ptr<fe::World> world;
  std::unique_ptr<fe::FluidNetwork> net;
};

Injected inject_and_fracture(int threads, std::size_t grain, bool drained = false) {
  fe::SpecimenSpec s;
  s.width = s.height = 0.04;
  s.radius_min = 0.5e-3;
  s.seed = 2;
  static const fe::Specimen sp = fe::make_specimen(lab().micro, s);
  fe::WorldSettings ws;
  ws.threads = threads;
  ws.grain = grain;
  Injected out;
  out.world = fe::make_world(sp, ws);
  out.net = std::make_unique<fe::FluidNetwork>();
  fe::World& w = *out.world;
  fe::FluidNetwork& net = *out.net;
  double cx = 0.02, cy = 0.02;
  fe::cut_borehole(w, cx, cy, 3e-3);
  for (std::size_t k = 0; k < 4; ++k) {
    w.walls.mode[k] = fe::WallMode::servo;
    w.walls.target[k] = k < 2 ? 2e6 : 1e6;
  }
  fe::run_to_equilibrium(w, 1e-3, 0.05, 30000, 100);
  net.params.viscosity = 0.01;
  net.params.bulk_modulus = 2e9;
  net.params.rate = 2e-3;
  net.params.borehole_x = cx;
  net.params.borehole_y = cy;
  net.params.drained = drained;
  build_fluid_network(w, 1e-15, net);
  w.fluid = &net;
  w.clear_topology_changed();
  w.compute_timestep();
  w.settings.damping = 0.1;
  if (net.borehole < 0) return out;
  for (int i = 0; i < 60 && (w.cracks.size() < 10 || net.rebuilds < 3); ++i) w.run(500);
  return out;
}

}  // namespace

TEST(Fluid, MassIsConservedThroughFracturingAndRebuilds) {
  Injected run = inject_and_fracture(1, fe::kGrain);
  const fe::World& w = *run.world;
  const fe::FluidNetwork& net = *run.net;
  ASSERT_GE(net.borehole, 0);
  ASSERT_TRUE(w.health.ok()) << fe::to_string(w.health.status) << " at step "
                             << w.health.failed_step << " value " << w.health.failed_value;
  EXPECT_GE(w.cracks.size(), 10u);
  EXPECT_GE(net.rebuilds, 3u);
  EXPECT_GT(net.injected, 0.0);
  EXPECT_LT(net.mass_balance_error(), 1e-9);
  for (double p : net.pressure) EXPECT_TRUE(std::isfinite(p));
}

// The coupled step (the fluid stages included: flow, clusters, pressure
// forces, fluid stiffness) gives the same bits at any thread count, sealed
// and drained; a small grain makes every parallel loop split.
TEST(Fluid, CoupledRunGivesSameBitsAtOneTwoAndFourThreads) {
  for (bool drained : {false, true}) {
    Injected one = inject_and_fracture(1, 64, drained);
    ASSERT_GE(one.net->borehole, 0) << drained;
    ASSERT_GE(one.world->cracks.size(), 10u) << drained;
    if (drained) {
      EXPECT_GT(one.net->outflow, 0.0);
    }
    for (int threads : {2, 4}) {
      Injected other = inject_and_fracture(threads, 64, drained);
      EXPECT_EQ(other.world->steps, one.world->steps) << threads << " drained " << drained;
      EXPECT_EQ(other.world->state_hash(), one.world->state_hash()) << threads << " drained " << drained;
      EXPECT_EQ(other.net->mass, one.net->mass) << threads << " drained " << drained;
      EXPECT_EQ(other.net->pressure, one.net->pressure) << threads << " drained " << drained;
      EXPECT_EQ(other.net->outflow, one.net->outflow) << threads << " drained " << drained;
    }
  }
}

// select(c, a, b) is c ? a : b to the bit: signed zeros and NaN included.
TEST(Fluid, SelectIsTheTernaryToTheBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double a : {1.5, -0.0, 0.0, -2.0, nan}) {
    for (double b : {-0.0, 0.0, 3.0, std::numeric_limits<double>::infinity()}) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(fe::select(true, a, b)), std::bit_cast<std::uint64_t>(a));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(fe::select(false, a, b)), std::bit_cast<std::uint64_t>(b));
    }
  }
}

// The pore volumes' sector angles use fast_atan2: within 2e-10 rad of
// std::atan2 everywhere, with its signs on the axes and at zero.
TEST(Fluid, FastAtan2MatchesTheLibrary) {
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    double t = 2.0 * 3.141592653589793 * i / 2000.0;
    for (double r : {1e-9, 1.0, 3e5}) {
      double y = r * std::sin(t), x = r * std::cos(t);
      worst = std::max(worst, std::fabs(fe::fast_atan2(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, 2e-10);
  for (double y : {0.0, -0.0, 1.0, -1.0}) {
    for (double x : {0.0, -0.0, 1.0, -1.0, 1e-300}) {
      EXPECT_NEAR(fe::fast_atan2(y, x), std::atan2(y, x), 2e-10) << y << " " << x;
      EXPECT_EQ(std::signbit(fe::fast_atan2(y, x)), std::signbit(std::atan2(y, x))) << y << " " << x;
    }
  }
}

// Leak-off from an open slot (the open-fractures issue; engine/labtest.h
// leak_off_test). Rule, fixed before the first run: over diffusion lengths
// of 2 to 5 mm, V / (P sqrt t) at the window's end is the same within 10 %
// for two slot lengths and two borehole sizes (model 5 throttled every pipe
// of a large domain by its centroid's distance, which would make the
// coefficient depend on the slot's size). The slope of log V against log t
// is printed, not asserted: 0.74 here and 0.62 in a 1D scene (decisions 0015
// and 0021, bench/leak_off_slope), not yet Carter's 1/2.
TEST(Fluid, LeakOffFromAnOpenSlotFollowsCarter) {
  fe::SpecimenSpec s;
  s.width = 0.06;
  s.height = 0.03;
  s.radius_min = 0.5e-3;
  s.seed = 3;
  const fe::Specimen sp = fe::make_specimen(lab().micro, s);
  std::vector<fe::LeakOffResult> runs;
  for (double half_length : {8e-3, 14e-3}) {
    for (double r_bh : {2e-3, 4e-3}) {
      fe::LeakOffOptions o;
      o.half_length = half_length;
      o.borehole_radius = r_bh;
      const fe::LeakOffResult r = fe::leak_off_test(sp, o);
      EXPECT_TRUE(r.ok);
      std::printf("L %.0f mm, r_bh %.0f mm: perimeter %.1f mm, D %.3g m^2/s, slope %.3f, V/(P sqrt t) %.4g\n",
                  half_length * 1e3, r_bh * 1e3, r.perimeter * 1e3, r.diffusivity, r.slope, r.coefficient);
      runs.push_back(r);
    }
  }
  for (const fe::LeakOffResult& r : runs) EXPECT_NEAR(r.coefficient / runs[0].coefficient, 1.0, 0.10);
}
