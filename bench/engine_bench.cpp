// Mechanical engine benchmark: particle-steps per second on a bonded
// specimen of about 10,000 particles under biaxial servo load, at 1 and 2
// threads, and peak memory per particle; then the same specimen under a
// shuffled numbering. Prints figures; never fails on time.
//   engine_bench [particles=10000] [steps=3000] [specimen-cache-file]
// With a cache file the specimen is read from it when it holds the same
// specimen, and written to it otherwise (genesis of 10,000 disks is minutes).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string>
#include <vector>

#include "engine/genesis.h"
#include "engine/materials.h"

namespace fe = fracmap::engine;

namespace {

// The specimen under a fixed pseudo-random numbering (i -> (i * m + 11) mod n).
fe::Specimen shuffled_copy(const fe::Specimen& s) {
  const std::size_t n = s.particle_count();
  std::size_t mult = 7919;
  while (std::gcd(mult, n) != 1) mult += 2;
  std::vector<std::uint32_t> to(n);
  for (std::size_t i = 0; i < n; ++i) to[i] = static_cast<std::uint32_t>((i * mult + 11) % n);
  return fe::renumbered(s, to);
}

}  // namespace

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
  fe::Specimen s;
  bool cached = false;
  if (argc > 3) {
    std::ifstream in(argv[3], std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string error;
    cached = !bytes.empty() && fe::from_bytes(bytes, s, error) &&
             fe::specimen_key(s.material, s.spec) == fe::specimen_key(c->micro, spec);
  }
  if (!cached) {
    fe::GenesisOptions g;
    g.threads = 2;
    s = fe::make_specimen(c->micro, spec, g);
    if (argc > 3) {
      std::vector<std::uint8_t> bytes = fe::to_bytes(s);
      std::ofstream out(argv[3], std::ios::binary);
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
  }
  double genesis = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("specimen particles=%zu bonds=%zu %s_s=%.1f genesis_steps=%llu\n",
              s.particle_count(), s.bond_a.size(), cached ? "load" : "genesis", genesis,
              static_cast<unsigned long long>(s.genesis_steps));
  // Genesis numbers the disks along a Z-order curve; a shuffled copy of
  // the same specimen shows what that memory locality is worth.
  const fe::Specimen shuffled = shuffled_copy(s);
  for (int pass = 0; pass < 4; ++pass) {
    const int threads = 1 + pass % 2;
    const bool shuffle = pass >= 2;
    fe::WorldSettings ws;
    ws.threads = threads;
    ws.damping = 0.05;
    auto w = fe::make_world(shuffle ? shuffled : s, ws);
    for (std::size_t k = 0; k < 4; ++k) {
      w->walls.mode[k] = fe::WallMode::servo;
      w->walls.target[k] = k < 2 ? 10e6 : 5e6;
    }
    w->run(200);  // warm-up: first neighbour build, servo start
    auto t1 = std::chrono::steady_clock::now();
    w->run(steps);
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    double rate = static_cast<double>(w->particles.size()) * static_cast<double>(steps) / wall;
    std::printf("%sparticle_steps_per_s threads=%d value=%.4g\n", shuffle ? "shuffled_" : "",
                threads, rate);
    // The hash shows that a speed change kept the bits, and that both
    // thread counts agree.
    std::printf("  status=%s rebuilds=%llu cracks=%zu pairs=%zu dt=%.3g s state_hash=%016llx\n",
                std::string(fe::to_string(w->health.status)).c_str(),
                static_cast<unsigned long long>(w->rebuilds), w->cracks.size(),
                w->contacts.size(), w->dt,
                static_cast<unsigned long long>(w->state_hash()));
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
