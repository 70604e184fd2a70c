// Coupled benchmark: particle-steps per second of the fast laboratory scene
// (preset zhou2008-lab, fidelity fast) during injection, at 1 and 2
// threads. Prints figures; never fails on time. Injected time is the
// fidelity's (time scale 3000: 3 s injected is 1 ms simulated, ~7,000 steps).
//   coupled_bench [injected_s=3] [cache_dir=/tmp/fracmap-bench-cache] [threads=1,2] [fidelity=fast]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/grading.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"
#include "studies/specimen_cache.h"

namespace fe = fracmap::engine;

int main(int argc, char** argv) {
  const double injected_s = argc > 1 ? std::atof(argv[1]) : 3.0;
  const std::string cache_dir = argc > 2 ? argv[2] : "/tmp/fracmap-bench-cache";
  // Thread counts to run, comma-separated (one count alone: for profilers).
  const std::string fidelity = argc > 4 ? argv[4] : "fast";
  std::vector<int> counts;
  for (const char* c = argc > 3 ? argv[3] : "1,2"; *c != '\0';) {
    char* end = nullptr;
    const long n = std::strtol(c, &end, 10);
    if (end == c || n < 1 || n > 1024) {
      std::fprintf(stderr, "coupled_bench: threads must be a list like 1,2 (each 1-1024), got '%s'\n", c);
      return 2;
    }
    counts.push_back(static_cast<int>(n));
    c = *end == ',' ? end + 1 : end;
  }
  // The preset as shipped, only shortened.
  std::string text = fmt::format(
      "preset = \"zhou2008-lab\"\nfidelity = \"{}\"\n[injection]\nduration_s = {}\n"
      "[outputs]\nsnapshot_times_s = []\n",
      fidelity, injected_s);
  fe::Scene scene = fracmap::study::load_scene_text(text, "coupled_bench.toml");
  fracmap::study::SpecimenCache cache{cache_dir};
  auto specimen = cache.get(scene.material, fe::genesis_spec(scene), 2);
  for (int threads : counts) {
    scene.numerics.threads = threads;
    fe::SimulationResult r = fe::simulate(scene, *specimen);
    double fluid_s = r.stage_seconds[static_cast<std::size_t>(fe::Stage::fluid_step)];
    double total = 0.0;
    for (double v : r.stage_seconds) total += v;
    std::printf("particle_steps_per_s threads=%d coupled=1 value=%.4g\n", threads,
                static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.wall_s);
    std::printf("  particles=%zu steps=%llu wall_s=%.1f dt=%.3g status=%s fluid_share=%.2f "
                "implicit=%llu explicit=%llu rebuilds=%llu\n",
                r.particles, static_cast<unsigned long long>(r.steps), r.wall_s, r.dt,
                std::string(fe::to_string(r.status)).c_str(), total > 0 ? fluid_s / total : 0.0,
                static_cast<unsigned long long>(r.fluid_implicit_steps),
                static_cast<unsigned long long>(r.fluid_explicit_steps),
                static_cast<unsigned long long>(r.fluid_rebuilds));
  }
  return 0;
}
