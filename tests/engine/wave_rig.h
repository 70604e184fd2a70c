#pragma once
// The wave tests' start (test_wave.cpp, test_graded.cpp): a specimen brought
// to rest with damping, then frozen there, undamped and with unbreakable
// bonds, so that a pulse travels through an elastic packing.
#include <limits>
#include <memory>

#include "engine/genesis.h"
#include "engine/world.h"

namespace fracmap::engine::test {

inline std::unique_ptr<World> elastic_world_at_rest(const Specimen& s) {
  WorldSettings ws;
  ws.damping = 0.7;
  auto w = make_world(s, ws);
  run_to_equilibrium(*w, 1e-4, 1.0, 40000, 100);
  w->freeze();
  w->settings.damping = 0.0;
  for (std::size_t k = 0; k < w->bonds.size(); ++k) {
    w->bonds.tensile_strength[k] = w->bonds.shear_strength[k] = std::numeric_limits<double>::infinity();
  }
  return w;
}

}  // namespace fracmap::engine::test
