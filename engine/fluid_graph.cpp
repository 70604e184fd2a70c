#include "engine/fluid_graph.h"

#include <algorithm>
#include <cmath>

#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

PoreGraph build_pore_graph(const World& w) {
  const Particles& p = w.particles;
  const double open_gap = kOpenEdgeGap * w.min_radius();
  PoreGraph g;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    const std::uint32_t a = w.bonds.a[k], b = w.bonds.b[k];
    bool edge = w.bonds.intact[k] != 0;
    if (!edge) {
      double gap = length(p.x[b] - p.x[a], p.y[b] - p.y[a]) - p.radius[a] - p.radius[b];
      edge = gap < open_gap;
    }
    if (edge) g.edges.push_back({a, b});
  }
  for (std::size_t k = 0; k < w.contacts.size(); ++k) {
    if (w.contacts.touching[k]) g.edges.push_back({w.contacts.a[k], w.contacts.b[k]});
  }
  std::sort(g.edges.begin(), g.edges.end(), [](const GraphEdge& x, const GraphEdge& y) {
    return x.u != y.u ? x.u < y.u : x.v < y.v;
  });
  g.edges.erase(std::unique(g.edges.begin(), g.edges.end(),
                            [](const GraphEdge& x, const GraphEdge& y) { return x.u == y.u && x.v == y.v; }),
                g.edges.end());
  const std::size_t n = p.size();
  g.start.assign(n + 1, 0);
  for (const GraphEdge& e : g.edges) {
    g.start[e.u + 1] += 1;
    g.start[e.v + 1] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) g.start[i + 1] += g.start[i];
  g.nbr.resize(g.start[n]);
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (const GraphEdge& e : g.edges) {
    g.nbr[fill[e.u]++] = e.v;
    g.nbr[fill[e.v]++] = e.u;
  }
  // Counter-clockwise order around each vertex (ties by id, for determinism).
  for (std::size_t i = 0; i < n; ++i) {
    auto b = g.nbr.begin() + g.start[i], e = g.nbr.begin() + g.start[i + 1];
    std::sort(b, e, [&](std::uint32_t x, std::uint32_t y) {
      double ax = std::atan2(p.y[x] - p.y[i], p.x[x] - p.x[i]);
      double ay = std::atan2(p.y[y] - p.y[i], p.x[y] - p.x[i]);
      return ax != ay ? ax < ay : x < y;
    });
  }
  g.owner.resize(g.nbr.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t h = g.start[i]; h < g.start[i + 1]; ++h) g.owner[h] = static_cast<std::uint32_t>(i);
  }
  g.twin.resize(g.nbr.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t h = g.start[i]; h < g.start[i + 1]; ++h) {
      std::uint32_t v = g.nbr[h];
      for (std::uint32_t t = g.start[v]; t < g.start[v + 1]; ++t) {
        if (g.nbr[t] == i) {
          g.twin[h] = t;
          break;
        }
      }
    }
  }
  return g;
}

namespace {

void polygon_area(const Particles& p, PoreFace& f) {
  double a = 0.0, sx = 0.0, sy = 0.0;
  const std::size_t n = f.verts.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t i = f.verts[k], j = f.verts[next_around(k, n)];
    double cr = p.x[i] * p.y[j] - p.x[j] * p.y[i];
    a += cr;
    sx += (p.x[i] + p.x[j]) * cr;
    sy += (p.y[i] + p.y[j]) * cr;
  }
  f.area = 0.5 * a;
  if (std::fabs(a) > 0.0) {
    f.cx = sx / (3.0 * a);
    f.cy = sy / (3.0 * a);
  } else {
    for (std::uint32_t i : f.verts) {
      f.cx += p.x[i];
      f.cy += p.y[i];
    }
    f.cx /= static_cast<double>(n);
    f.cy /= static_cast<double>(n);
  }
}

}  // namespace

std::vector<PoreFace> trace_faces(const Particles& p, PoreGraph& g) {
  g.face.assign(g.nbr.size(), -1);
  std::vector<PoreFace> faces;
  for (std::uint32_t h0 = 0; h0 < g.nbr.size(); ++h0) {
    if (g.face[h0] >= 0) continue;
    PoreFace f;
    auto id = static_cast<std::int64_t>(faces.size());
    std::uint32_t h = h0;
    for (std::size_t guard = 0; guard <= g.nbr.size(); ++guard) {
      g.face[h] = id;
      f.verts.push_back(g.owner[h]);
      // h: u -> v. At v take the neighbour just clockwise of u.
      std::uint32_t t = g.twin[h];  // v -> u in v's list
      std::uint32_t v = g.owner[t];
      std::uint32_t deg = g.start[v + 1] - g.start[v];
      std::uint32_t pos = t - g.start[v];
      h = g.start[v] + (pos + deg - 1) % deg;
      if (h == h0) break;
    }
    polygon_area(p, f);
    faces.push_back(std::move(f));
  }
  return faces;
}

bool point_in_polygon(const Particles& p, const std::uint32_t* verts, std::size_t n, double x,
                      double y) {
  bool in = false;
  for (std::size_t k = 0, m = n - 1; k < n; m = k++) {
    double xi = p.x[verts[k]], yi = p.y[verts[k]], xj = p.x[verts[m]], yj = p.y[verts[m]];
    if (((yi > y) != (yj > y)) && (x < (xj - xi) * (y - yi) / (yj - yi) + xi)) in = !in;
  }
  return in;
}

std::int64_t find_bond(const Bonds& bd, std::uint32_t a, std::uint32_t b) {
  std::size_t l = 0, r = bd.size();
  while (l < r) {
    std::size_t m = (l + r) / 2;
    if (bd.a[m] < a || (bd.a[m] == a && bd.b[m] < b)) {
      l = m + 1;
    } else {
      r = m;
    }
  }
  return (l < bd.size() && bd.a[l] == a && bd.b[l] == b) ? static_cast<std::int64_t>(l) : -1;
}

}  // namespace fracmap::engine
