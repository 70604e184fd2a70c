#pragma once
// What one pair slot (a contact or a bond) applies this step. The four
// values sit together because the gather reads each particle's slots, the
// b-side ones by index: one cache line per slot instead of four.

namespace fracmap::engine {

struct SlotLoad {
  double fx = 0.0, fy = 0.0;   // N, force on the pair's b (on a: minus it)
  double m[2] = {0.0, 0.0};    // N*m, moments on a ([0]) and b ([1])
};

}  // namespace fracmap::engine
