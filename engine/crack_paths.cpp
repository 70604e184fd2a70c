#include "engine/crack_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace fracmap::engine::paths {

// Single-linkage components of points closer than `link`: label[i] is the
// smallest index of i's component. A cell grid of size `link` keeps it
// O(n) for spread-out cracks.
std::vector<std::size_t> link_components(const std::vector<double>& x, const std::vector<double>& y,
                                         double link) {
  const std::size_t n = x.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  if (n == 0 || !(link > 0.0)) return parent;
  double x0 = *std::min_element(x.begin(), x.end());
  double y0 = *std::min_element(y.begin(), y.end());
  auto cell_of = [&](double v, double origin) {
    return static_cast<std::int64_t>(std::floor((v - origin) / link));
  };
  std::vector<std::pair<std::pair<std::int64_t, std::int64_t>, std::size_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = {{cell_of(x[i], x0), cell_of(y[i], y0)}, i};
  std::sort(cells.begin(), cells.end());
  const double l2 = link * link;
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t cx = cell_of(x[i], x0), cy = cell_of(y[i], y0);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        std::pair<std::int64_t, std::int64_t> key{cx + dx, cy + dy};
        auto it = std::lower_bound(cells.begin(), cells.end(), key,
                                   [](const auto& c, const auto& k) { return c.first < k; });
        for (; it != cells.end() && it->first == key; ++it) {
          std::size_t j = it->second;
          if (j <= i) continue;
          double ddx = x[j] - x[i], ddy = y[j] - y[i];
          if (ddx * ddx + ddy * ddy > l2) continue;
          std::size_t ri = find(i), rj = find(j);
          if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
        }
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) parent[i] = find(i);
  return parent;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

Geometry crack_geometry(const Cracks& c, std::size_t n, const Frame& f, double bx, double by,
                        double borehole_radius, const ClassifyThresholds& th) {
  Geometry g;
  g.arrival = n;
  g.first_root = n;
  const double link = f.link, half_t = f.half_t, lh = f.lh;
  std::vector<double> x(c.x.begin(), c.x.begin() + static_cast<std::ptrdiff_t>(n));
  std::vector<double> y(c.y.begin(), c.y.begin() + static_cast<std::ptrdiff_t>(n));
  std::vector<std::size_t> label = link_components(x, y, link);
  // The hydraulic fracture: paths with a crack at the borehole wall.
  std::vector<std::uint8_t> hydraulic(n, 0);
  {
    std::size_t nearest = n;
    double best = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      double r = std::hypot(x[i] - bx, y[i] - by);
      if (borehole_radius > 0.0 && r <= borehole_radius + link) hydraulic[label[i]] = 1;
      if (r < best) {
        best = r;
        nearest = i;
      }
    }
    if (!(borehole_radius > 0.0) && nearest < n) hydraulic[label[nearest]] = 1;
  }
  auto on_hf = [&](std::size_t i) { return hydraulic[label[i]] != 0; };
  g.on_fracture.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.on_fracture[i] = on_hf(i) ? 1 : 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!on_hf(i)) continue;
    g.hydraulic_cracks += 1;
    const bool near_edge = !c.any_band[i] && c.across[i] > half_t && c.across[i] - half_t <= link &&
                           std::fabs(c.along[i]) <= lh + link;
    if ((c.band[i] || near_edge) && g.arrival == n) g.arrival = i;  // time-ordered: the earliest
  }
  g.reached = g.arrival < n;

  // Through the band: far-side paths within its shadow (|along| <= L_h).
  std::vector<std::size_t> far, tip;
  for (std::size_t i = 0; i < n; ++i) {
    if (c.any_band[i]) continue;
    if (std::fabs(c.along[i]) > lh) {
      if (on_hf(i)) tip.push_back(i);
      if (on_hf(i) && c.across[i] < -half_t) g.tip_cracks += 1;
    } else if (c.across[i] < -half_t) {
      far.push_back(i);
    }
  }
  auto components_of = [&](const std::vector<std::size_t>& members) {
    std::vector<double> mx(members.size()), my(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) {
      mx[k] = x[members[k]];
      my[k] = y[members[k]];
    }
    return link_components(mx, my, link);
  };
  const double cross_distance = std::max(th.cross_diameters * f.d, th.cross_fraction * lh);
  struct Path {
    bool rooted = false;
    std::size_t count = 0;
    double reach = 0.0;
  };
  {
    std::vector<std::size_t> flabel = components_of(far);
    std::vector<Path> paths(far.size());
    auto beyond = [&](std::size_t i) { return -c.across[i] - half_t; };
    auto is_root = [&](std::size_t i) { return beyond(i) <= link; };
    for (std::size_t k = 0; k < far.size(); ++k) {
      Path& p = paths[flabel[k]];
      p.count += 1;
      p.reach = std::max(p.reach, beyond(far[k]));
      if (is_root(far[k])) p.rooted = true;
    }
    auto crossing = [&](const Path& p) {
      return p.rooted && p.reach >= cross_distance && p.count >= th.cross_min_cracks;
    };
    for (const Path& p : paths) {
      if (!p.rooted) continue;
      g.far_cracks += p.count;
      g.far_reach = std::max(g.far_reach, p.reach);
      if (crossing(p)) g.crossing_cracks += p.count;
    }
    // Strands: roots of crossing paths, split where they lie farther apart
    // along the band than the strand separation.
    std::vector<double> roots;
    for (std::size_t k = 0; k < far.size(); ++k) {
      std::size_t i = far[k];
      if (!crossing(paths[flabel[k]]) || !is_root(i)) continue;
      roots.push_back(c.along[i]);
      if (g.first_root == n || i < g.first_root) g.first_root = i;
    }
    std::sort(roots.begin(), roots.end());
    const double separation = th.strand_separation_diameters * f.d;
    for (std::size_t k = 0; k < roots.size(); ++k) {
      if (k == 0 || roots[k] - roots[k - 1] > separation) g.through_strands += 1;
    }
  }
  // Out of the tip: hydraulic-fracture paths past an end of the band,
  // rooted at that end, reaching the crossing distance beyond it.
  {
    std::vector<std::size_t> tlabel = components_of(tip);
    std::vector<Path> paths(tip.size());
    std::vector<double> end_sign(tip.size(), 0.0);
    for (std::size_t k = 0; k < tip.size(); ++k) {
      std::size_t i = tip[k];
      Path& p = paths[tlabel[k]];
      const double past = std::fabs(c.along[i]) - lh;
      if (end_sign[tlabel[k]] == 0.0) end_sign[tlabel[k]] = c.along[i] > 0.0 ? 1.0 : -1.0;
      p.count += 1;
      p.reach = std::max(p.reach, past);
      if (past <= link && std::fabs(c.across[i]) <= half_t + link) p.rooted = true;
    }
    bool end_has[2] = {false, false};
    for (std::size_t k = 0; k < tip.size(); ++k) {
      if (tlabel[k] != k) continue;
      const Path& p = paths[k];
      if (p.rooted && p.reach >= cross_distance && p.count >= th.cross_min_cracks) {
        end_has[end_sign[k] > 0.0 ? 1 : 0] = true;
      }
    }
    g.tip_strands = static_cast<std::size_t>(end_has[0]) + static_cast<std::size_t>(end_has[1]);
  }
  return g;
}

}  // namespace fracmap::engine::paths
