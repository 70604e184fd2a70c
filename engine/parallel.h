#pragma once
// Deterministic parallel loops. Every loop writes only its own slots, so the
// result does not depend on how TBB splits the range; reductions add
// fixed-size blocks and combine the block sums in block order, so they give
// the same bits at any thread count.
#include <cstddef>
#include <vector>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

namespace fracmap::engine {

// Items per TBB task, at least. 512, not 2048: at fast level (~2,800 disks)
// 2048 left every per-particle loop serial (decision 0014).
inline constexpr std::size_t kGrain = 512;
inline constexpr std::size_t kReduceBlock = 4096; // items per reduction block

// Runs body(i) for i in [0, n). Serial below one grain or with one thread.
template <class Body>
void parallel_for_each(std::size_t n, int threads, const Body& body,
                       std::size_t grain = kGrain) {
  if (threads <= 1 || n < 2 * grain) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

// Runs body(begin, end) over consecutive sub-ranges covering [0, n): the
// hot loops keep their inner loop, and their array pointers hoisted, inside
// one call. Serial (one call) below two grains or with one thread.
template <class Body>
void parallel_for_range(std::size_t n, int threads, const Body& body,
                        std::size_t grain = kGrain) {
  if (threads <= 1 || n < 2 * grain) {
    if (n) body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
}

// Sum of term(i) over [0, n), bit-identical at any thread count.
template <class Term>
double deterministic_sum(std::size_t n, int threads, const Term& term) {
  std::size_t blocks = (n + kReduceBlock - 1) / kReduceBlock;
  if (blocks <= 1) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += term(i);
    return s;
  }
  std::vector<double> partial(blocks, 0.0);
  parallel_for_each(blocks, threads, [&](std::size_t b) {
    double s = 0.0;
    std::size_t end = (b + 1) * kReduceBlock < n ? (b + 1) * kReduceBlock : n;
    for (std::size_t i = b * kReduceBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }, 1);
  double s = 0.0;
  for (double p : partial) s += p;
  return s;
}

}  // namespace fracmap::engine
