#pragma once
// Neighbour search on a uniform cell grid: linear in the number of
// particles. Produces the Verlet pair list used by the contact stage.
#include <cstdint>
#include <vector>

#include "engine/particles.h"

namespace fracmap::engine {

// All pairs (a < b) with centre distance < r_a + r_b + skin, sorted by
// (a, b). Deterministic for any thread count.
void find_pairs(const Particles& p, double skin, int threads, std::vector<std::uint32_t>& a,
                std::vector<std::uint32_t>& b);

// CSR incidence of a sorted pair list: pairs where i is `a` are
// [first_a[i], first_a[i+1]); pairs where i is `b` are listed in
// as_b[first_b[i] .. first_b[i+1]) in increasing pair order.
void build_incidence(std::size_t n_particles, const std::vector<std::uint32_t>& a,
                     const std::vector<std::uint32_t>& b, std::vector<std::uint32_t>& first_a,
                     std::vector<std::uint32_t>& first_b, std::vector<std::uint32_t>& as_b);

}  // namespace fracmap::engine
