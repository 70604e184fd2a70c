#include "engine/neighbors.h"

#include <algorithm>
#include <cmath>

#include "engine/parallel.h"

namespace fracmap::engine {

namespace {

struct Grid {
  double x0 = 0.0, y0 = 0.0, cell = 1.0;
  std::int64_t nx = 1, ny = 1;
  std::vector<std::uint32_t> start;  // size nx*ny + 1
  std::vector<std::uint32_t> items;  // particle ids, grouped by cell, ascending within a cell
  std::vector<std::int64_t> cx, cy;  // cell coordinates of each particle

  void build(const Particles& p, double skin) {
    std::size_t n = p.size();
    double xmin = p.x[0], xmax = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      xmin = std::min(xmin, p.x[i]);
      xmax = std::max(xmax, p.x[i]);
      ymin = std::min(ymin, p.y[i]);
      ymax = std::max(ymax, p.y[i]);
      rmax = std::max(rmax, p.radius[i]);
    }
    cell = 2.0 * rmax + skin;
    // Scattered particles would make the grid huge: keep it near 2N cells.
    double cells = ((xmax - xmin) / cell + 1.0) * ((ymax - ymin) / cell + 1.0);
    double limit = 2.0 * static_cast<double>(n) + 16.0;
    if (!(cells <= limit)) cell *= std::sqrt(cells / limit) + 1e-9;
    x0 = xmin;
    y0 = ymin;
    nx = static_cast<std::int64_t>((xmax - xmin) / cell) + 1;
    ny = static_cast<std::int64_t>((ymax - ymin) / cell) + 1;
    std::size_t ncell = static_cast<std::size_t>(nx * ny);
    start.assign(ncell + 1, 0);
    cx.resize(n);
    cy.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      cx[i] = std::clamp(static_cast<std::int64_t>((p.x[i] - x0) / cell), std::int64_t{0}, nx - 1);
      cy[i] = std::clamp(static_cast<std::int64_t>((p.y[i] - y0) / cell), std::int64_t{0}, ny - 1);
      start[static_cast<std::size_t>(cy[i] * nx + cx[i]) + 1] += 1;
    }
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    items.resize(n);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      items[fill[static_cast<std::size_t>(cy[i] * nx + cx[i])]++] = static_cast<std::uint32_t>(i);
    }
  }
};

// Visits candidate partners j > i of particle i within range.
template <class Visit>
void for_partners(const Particles& p, const Grid& g, double skin, std::size_t i, Visit&& visit) {
  double xi = p.x[i], yi = p.y[i], ri = p.radius[i];
  for (std::int64_t dy = -1; dy <= 1; ++dy) {
    std::int64_t y = g.cy[i] + dy;
    if (y < 0 || y >= g.ny) continue;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      std::int64_t x = g.cx[i] + dx;
      if (x < 0 || x >= g.nx) continue;
      std::size_t c = static_cast<std::size_t>(y * g.nx + x);
      for (std::uint32_t s = g.start[c]; s < g.start[c + 1]; ++s) {
        std::uint32_t j = g.items[s];
        if (j <= i) continue;
        double ddx = p.x[j] - xi, ddy = p.y[j] - yi;
        double reach = ri + p.radius[j] + skin;
        if (ddx * ddx + ddy * ddy < reach * reach) visit(j);
      }
    }
  }
}

}  // namespace

void find_pairs(const Particles& p, double skin, int threads, std::vector<std::uint32_t>& a,
                std::vector<std::uint32_t>& b) {
  std::size_t n = p.size();
  a.clear();
  b.clear();
  if (n < 2) return;
  Grid g;
  g.build(p, skin);
  std::vector<std::uint32_t> count(n + 1, 0);
  parallel_for_each(n, threads, [&](std::size_t i) {
    std::uint32_t c = 0;
    for_partners(p, g, skin, i, [&](std::uint32_t) { ++c; });
    count[i + 1] = c;
  }, 512);
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];
  a.resize(count[n]);
  b.resize(count[n]);
  parallel_for_each(n, threads, [&](std::size_t i) {
    std::uint32_t k = count[i];
    for_partners(p, g, skin, i, [&](std::uint32_t j) {
      a[k] = static_cast<std::uint32_t>(i);
      b[k] = j;
      ++k;
    });
    std::sort(b.begin() + count[i], b.begin() + count[i + 1]);
  }, 512);
}

void build_incidence(std::size_t n_particles, const std::vector<std::uint32_t>& a,
                     const std::vector<std::uint32_t>& b, std::vector<std::uint32_t>& first_a,
                     std::vector<std::uint32_t>& first_b, std::vector<std::uint32_t>& as_b) {
  first_a.assign(n_particles + 1, 0);
  first_b.assign(n_particles + 1, 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    first_a[a[k] + 1] += 1;
    first_b[b[k] + 1] += 1;
  }
  for (std::size_t i = 0; i < n_particles; ++i) {
    first_a[i + 1] += first_a[i];
    first_b[i + 1] += first_b[i];
  }
  as_b.resize(b.size());
  std::vector<std::uint32_t> fill(first_b.begin(), first_b.end() - 1);
  for (std::size_t k = 0; k < b.size(); ++k) as_b[fill[b[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace fracmap::engine
