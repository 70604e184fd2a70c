// Mechanical engine benchmark: particle-steps per second on a bonded
// specimen of about 10,000 particles under biaxial servo load, at 1 and 2
// threads, and peak memory per particle. Prints figures; never fails on time.
//   engine_bench [particles=10000] [steps=3000]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/genesis.h"
#include "engine/materials.h"

namespace fe = fracmap::engine;

int main(int argc, char** argv) {
  const double particles = argc > 1 ? std::atof(argv[1]) : 10000.0;
  const auto steps = static_cast<std::uint64_t>(argc > 2 ? std::atof(argv[2]) : 3000.0);
  const fe::CalibratedMaterial* c = fe::find_calibrated("lab", "fast");
  if (!c) return 1;
  fe::SpecimenSpec spec;
  spec.radius_min = c->radius_min;
  // Box sized for the requested particle count at the fast resolution.
  fe::SpecimenSpec unit = spec;
  unit.width = unit.height = 1.0;
  double side = std::sqrt(particles / static_cast<double>(fe::expected_particle_count(unit)));
  spec.width = spec.height = side;
  auto t0 = std::chrono::steady_clock::now();
  fe::GenesisOptions g;
  g.threads = 2;
  fe::Specimen s = fe::make_specimen(c->micro, spec, g);
  double genesis = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("specimen particles=%zu bonds=%zu genesis_s=%.1f genesis_steps=%llu\n",
              s.particle_count(), s.bond_a.size(), genesis,
              static_cast<unsigned long long>(s.genesis_steps));
  for (int threads : {1, 2}) {
    fe::WorldSettings ws;
    ws.threads = threads;
    ws.damping = 0.05;
    auto w = fe::make_world(s, ws);
    for (std::size_t k = 0; k < 4; ++k) {
      w->walls.mode[k] = fe::WallMode::servo;
      w->walls.target[k] = k < 2 ? 10e6 : 5e6;
    }
    w->run(200);  // warm-up: first neighbour build, servo start
    auto t1 = std::chrono::steady_clock::now();
    w->run(steps);
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    double rate = static_cast<double>(w->particles.size()) * static_cast<double>(steps) / wall;
    std::printf("particle_steps_per_s threads=%d value=%.4g\n", threads, rate);
    std::printf("  status=%s rebuilds=%llu cracks=%zu dt=%.3g s\n",
                std::string(fe::to_string(w->health.status)).c_str(),
                static_cast<unsigned long long>(w->rebuilds), w->cracks.size(), w->dt);
    double total = 0.0;
    for (double v : w->profile.seconds) total += v;
    for (std::size_t k = 0; k < w->profile.seconds.size(); ++k) {
      if (w->profile.calls[k] == 0) continue;
      std::printf("  stage %-18s %6.1f%%\n", std::string(fe::kStageNames[k]).c_str(),
                  100.0 * w->profile.seconds[k] / (total > 0 ? total : 1.0));
    }
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  double peak = static_cast<double>(ru.ru_maxrss) * 1024.0;
  std::printf("peak_memory_bytes value=%.4g\n", peak);
  std::printf("peak_memory_per_particle_bytes value=%.4g\n",
              peak / static_cast<double>(s.particle_count()));
  return 0;
}
