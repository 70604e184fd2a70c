#pragma once
// Counter-based random numbers: value k of stream (seed, stream) is a pure
// function of its arguments, so genesis is reproducible whatever the order
// in which values are drawn and at any thread count.
#include <cmath>
#include <cstdint>

namespace fracmap::engine {

inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class CounterRng {
 public:
  CounterRng(std::uint64_t seed, std::uint64_t stream)
      : key_(splitmix64(seed ^ splitmix64(stream + 0x632BE59BD9B4E019ull))) {}

  std::uint64_t bits(std::uint64_t counter) const { return splitmix64(key_ ^ splitmix64(counter)); }

  // Uniform in [0, 1), 53 random bits.
  double uniform(std::uint64_t counter) const {
    return static_cast<double>(bits(counter) >> 11) * 0x1.0p-53;
  }

  // Standard normal from two uniforms (Box-Muller), counters 2k and 2k+1.
  double normal(std::uint64_t k) const {
    double u1 = uniform(2 * k);
    double u2 = uniform(2 * k + 1);
    if (u1 < 1e-300) u1 = 1e-300;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t key_;
};

}  // namespace fracmap::engine
