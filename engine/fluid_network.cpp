// Fluid network: build, rebuild with mass carry-over, geometry and the
// permeability figures (PHYSICS.md 2).
#include <algorithm>
#include <cmath>

#include "engine/fluid.h"
#include "engine/fluid_graph.h"
#include "engine/grading.h"
#include "engine/parallel.h"
#include "engine/prefracture.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

constexpr double kPi = 3.141592653589793;

// The gather indices of FluidNetwork (fluid.h): per domain its pipes, per
// particle its edge ends, each ascending, by counting sorts that keep the
// serial order.
void index_network(FluidNetwork& net, std::size_t particles) {
  const std::size_t nd = net.domain_count(), np = net.pipe_p.size();
  std::vector<std::uint32_t>& pf = net.domain_pipe_first;
  pf.assign(nd + 1, 0);
  net.outer_pipes.clear();
  for (std::size_t k = 0; k < np; ++k) {
    pf[static_cast<std::size_t>(net.pipe_a[k]) + 1] += 1;
    if (net.pipe_b[k] >= 0) {
      pf[static_cast<std::size_t>(net.pipe_b[k]) + 1] += 1;
    } else {
      net.outer_pipes.push_back(static_cast<std::uint32_t>(k));
    }
  }
  for (std::size_t d = 0; d < nd; ++d) pf[d + 1] += pf[d];
  net.domain_pipe.resize(pf[nd]);
  std::vector<std::uint32_t> fill(pf.begin(), pf.end() - 1);
  for (std::size_t k = 0; k < np; ++k) {
    net.domain_pipe[fill[static_cast<std::size_t>(net.pipe_a[k])]++] = static_cast<std::uint32_t>(k);
    if (net.pipe_b[k] >= 0) net.domain_pipe[fill[static_cast<std::size_t>(net.pipe_b[k])]++] = static_cast<std::uint32_t>(k);
  }
  // Edge ends: 2s at vertex[s], 2s+1 at the next vertex around s's domain.
  const std::size_t slots = net.vertex.size();
  std::vector<std::uint32_t> at(2 * slots);
  for (std::size_t d = 0; d < nd; ++d) {
    const std::uint32_t b0 = net.first[d], n = net.first[d + 1] - b0;
    for (std::uint32_t k = 0; k < n; ++k) {
      at[2 * (b0 + k)] = net.vertex[b0 + k];
      at[2 * (b0 + k) + 1] = net.vertex[b0 + next_around(k, n)];
    }
  }
  std::vector<std::uint32_t>& ef = net.particle_end_first;
  ef.assign(particles + 1, 0);
  for (std::uint32_t i : at) ef[i + 1] += 1;
  for (std::size_t i = 0; i < particles; ++i) ef[i + 1] += ef[i];
  net.particle_end.resize(at.size());
  fill.assign(ef.begin(), ef.end() - 1);
  net.end_rank.resize(at.size());
  for (std::size_t c = 0; c < at.size(); ++c) {
    net.end_rank[c] = fill[at[c]];
    net.particle_end[fill[at[c]]++] = static_cast<std::uint32_t>(c);
  }
  net.end_force.assign(4 * slots, 0.0);
  net.end_stiffness.assign(2 * slots, 0.0);
  net.pipe_flux.assign(np, 0.0);
  net.grouping_stale = true;
}

using HalfEdgeMap = std::vector<std::pair<std::uint64_t, std::int64_t>>;

// Builds domains and pipes from the current graph into `net` (pressures
// and masses are left to the caller). Returns the half-edge -> domain map
// as sorted (key, domain) pairs.
HalfEdgeMap assemble(const World& w, FluidNetwork& net) {
  const Particles& p = w.particles;
  PoreGraph g = build_pore_graph(w);
  std::vector<PoreFace> faces = trace_faces(p, g);
  // Faces with non-positive signed area are outer faces: no fluid.
  std::vector<std::int64_t> domain_of(faces.size(), -1);
  net.first.assign(1, 0);
  net.vertex.clear();
  net.cx.clear();
  net.cy.clear();
  net.volume.clear();
  net.area.clear();
  net.kind.clear();
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (faces[f].area <= 0.0 || faces[f].verts.size() < 3) continue;
    domain_of[f] = static_cast<std::int64_t>(net.cx.size());
    net.vertex.insert(net.vertex.end(), faces[f].verts.begin(), faces[f].verts.end());
    net.first.push_back(static_cast<std::uint32_t>(net.vertex.size()));
    net.cx.push_back(faces[f].cx);
    net.cy.push_back(faces[f].cy);
    net.volume.push_back(0.0);  // filled by update_geometry below
    net.area.push_back(faces[f].area);
    net.kind.push_back(DomainKind::interior);
  }
  const std::size_t nd = net.cx.size();
  net.pressure.assign(nd, 0.0);
  net.mass.assign(nd, 0.0);
  // Pipes: one per edge whose two sides are different faces.
  net.pipe_p.clear();
  net.pipe_q.clear();
  net.pipe_a.clear();
  net.pipe_b.clear();
  net.pipe_w0.clear();
  net.pipe_bond.clear();
  for (std::uint32_t h = 0; h < g.nbr.size(); ++h) {
    std::uint32_t u = g.owner[h], v = g.nbr[h];
    if (u > v) continue;
    std::int64_t da = domain_of[static_cast<std::size_t>(g.face[h])];
    std::int64_t db = domain_of[static_cast<std::size_t>(g.face[g.twin[h]])];
    if (g.face[h] == g.face[g.twin[h]]) continue;
    if (da < 0 && db < 0) continue;
    if (da < 0) std::swap(da, db);
    net.pipe_p.push_back(u);
    net.pipe_q.push_back(v);
    net.pipe_a.push_back(da);
    net.pipe_b.push_back(db);
    net.pipe_bond.push_back(find_bond(w.bonds, u, v));
    double mx = 0.5 * (p.x[u] + p.x[v]), my = 0.5 * (p.y[u] + p.y[v]);
    net.pipe_w0.push_back(net.params.residual_aperture);
    // w0 grows as the cube root of the local grain scale (fluid.h).
    if (net.params.grading.graded()) {
      net.pipe_w0.back() *= std::cbrt(grading_scale(net.params.grading, mx, my));
    }
    // beta of the band that holds the pipe
    std::ptrdiff_t band = band_of(net.params.bands, net.params.band_origin_x,
                                  net.params.band_origin_y, mx, my);
    if (band >= 0) net.pipe_w0.back() *= net.params.bands[static_cast<std::size_t>(band)].aperture_ratio;
  }
  const std::size_t np = net.pipe_p.size();
  net.pipe_conductance.assign(np, 0.0);
  net.pipe_length.assign(np, 0.0);
  net.pipe_aperture.assign(np, 0.0);
  net.pipe_open.assign(np, 0);
  net.open_edge_lost = false;
  index_network(net, p.size());
  update_geometry(w, net);
  HalfEdgeMap map;
  map.reserve(g.nbr.size());
  for (std::uint32_t h = 0; h < g.nbr.size(); ++h) {
    std::int64_t d = domain_of[static_cast<std::size_t>(g.face[h])];
    if (d >= 0) map.emplace_back(half_edge_key(g.owner[h], g.nbr[h]), d);
  }
  std::sort(map.begin(), map.end());
  return map;
}

// The domain whose polygon holds the borehole centre, largest first; -1
// when the centre lies in the outer region.
std::int64_t domain_at_borehole(const World& w, const FluidNetwork& net) {
  std::int64_t found = -1;
  double best = -1.0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    const std::uint32_t* v = net.vertex.data() + net.first[d];
    const std::size_t n = net.first[d + 1] - net.first[d];
    if (point_in_polygon(w.particles, v, n, net.params.borehole_x, net.params.borehole_y) &&
        net.volume[d] > best) {
      best = net.volume[d];
      found = static_cast<std::int64_t>(d);
    }
  }
  return found;
}

// L of pipe k: the distance between the two domains' centroids, but at
// most the path through the edge's midpoint with each half capped at the
// pair's centre distance r_p + r_q (a pore of a dense packing is at most
// about two grains across, so the cap leaves pores alone; a large domain
// such as the borehole or a merged pore does not stretch the pipes around
// it).
// Outer pipes: twice the capped half.
}  // namespace

double pipe_length(const World& w, const FluidNetwork& net, std::size_t k) {
  const Particles& p = w.particles;
  const std::uint32_t i = net.pipe_p[k], j = net.pipe_q[k];
  const double mx = 0.5 * (p.x[i] + p.x[j]), my = 0.5 * (p.y[i] + p.y[j]);
  const double cap = p.radius[i] + p.radius[j];
  const auto a = static_cast<std::size_t>(net.pipe_a[k]);
  const double ha = std::min(length(net.cx[a] - mx, net.cy[a] - my), cap);
  if (net.pipe_b[k] < 0) return 2.0 * ha;
  const auto b = static_cast<std::size_t>(net.pipe_b[k]);
  const double hb = std::min(length(net.cx[b] - mx, net.cy[b] - my), cap);
  return std::min(length(net.cx[a] - net.cx[b], net.cy[a] - net.cy[b]), ha + hb);
}


void update_geometry(const World& w, FluidNetwork& net) {
  const Particles& p = w.particles;
  const double t = w.settings.thickness;
  const double floor = net.params.volume_floor;
  // Each domain writes only its own slots: parallel and deterministic.
  parallel_for_range(net.domain_count(), w.settings.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t d = begin; d < end; ++d) {
      const std::uint32_t* v = net.vertex.data() + net.first[d];
      std::size_t n = net.first[d + 1] - net.first[d];
      double a = 0.0, sx = 0.0, sy = 0.0, sectors = 0.0;
      // u, i, j: vertices k-1, k, k+1 around the polygon.
      std::uint32_t u = n ? v[n - 1] : 0, i = n ? v[0] : 0;
      for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t j = v[next_around(k, n)];
        double cr = p.x[i] * p.y[j] - p.x[j] * p.y[i];
        a += cr;
        sx += (p.x[i] + p.x[j]) * cr;
        sy += (p.y[i] + p.y[j]) * cr;
        double ax = p.x[j] - p.x[i], ay = p.y[j] - p.y[i];
        double bx = p.x[u] - p.x[i], by = p.y[u] - p.y[i];
        double ang = fast_atan2(ax * by - ay * bx, ax * bx + ay * by);
        if (ang <= 0.0) ang += 2.0 * kPi;
        sectors += 0.5 * ang * p.radius[i] * p.radius[i];
        u = i;
        i = j;
      }
      if (std::fabs(a) > 0.0) {
        net.cx[d] = sx / (3.0 * a);
        net.cy[d] = sy / (3.0 * a);
      }
      net.area[d] = 0.5 * a;
      net.volume[d] = std::max((0.5 * a - sectors) * t, floor);
    }
  }, w.settings.grain);
}

double FluidNetwork::total_mass() const {
  double s = 0.0, e = 0.0;
  for (double m : base) s += m;
  for (double m : mass) e += m;
  return s + e;
}

double FluidNetwork::mass_balance_error() const {
  // Stored change = excess + base moved at rebuilds (outflow where drained,
  // the gap at the walls where sealed).
  double base_now = 0.0, stored = 0.0;
  for (double m : base) base_now += m;
  for (double m : mass) stored += m;
  stored += base_now - initial_mass + at_walls;
  double net_in = injected + enclosed - outflow;
  double scale = std::max({std::fabs(injected), std::fabs(outflow), std::fabs(stored), 1e-300});
  return std::fabs(net_in - stored) / scale;
}

double FluidNetwork::network_area() const {
  double s = 0.0;
  for (double a : area) s += a;
  return s;
}

double FluidNetwork::network_permeability(const World& w, bool along_x) const {
  (void)w;
  double area_total = network_area();
  double s = 0.0;
  for (std::size_t k = 0; k < pipe_p.size(); ++k) {
    if (pipe_b[k] < 0 || pipe_open[k]) continue;
    std::size_t a = static_cast<std::size_t>(pipe_a[k]), b = static_cast<std::size_t>(pipe_b[k]);
    double dx = along_x ? cx[b] - cx[a] : cy[b] - cy[a];
    double wk = pipe_aperture[k];
    // Affine flow: a uniform gradient G drops G dx across the pipe, which
    // carries w^3 G dx / (12 mu L) over the distance dx.
    s += wk * wk * wk * dx * dx / pipe_length[k];
  }
  return area_total > 0.0 ? s / (12.0 * area_total) : 0.0;
}

double FluidNetwork::formula_permeability() const {
  double area_total = network_area();
  double s = 0.0;
  for (std::size_t k = 0; k < pipe_p.size(); ++k) {
    if (pipe_b[k] < 0 || pipe_open[k]) continue;
    double wk = pipe_aperture[k];
    s += pipe_length[k] * wk * wk * wk;
  }
  return area_total > 0.0 ? s / (12.0 * area_total) : 0.0;
}

void build_fluid_network(const World& w, double permeability, FluidNetwork& net) {
  const double rmin = w.min_radius();
  net.params.min_radius = rmin;
  net.params.volume_floor = 1e-3 * kPi * rmin * rmin * w.settings.thickness;
  net.params.residual_aperture = 1.0;  // provisional: lengths first
  assemble(w, net);
  // Residual aperture from the target permeability by the reference's
  // formula over the inner pipes: k = sum L w0^3 / (12 A).
  double area = net.network_area();
  double sum_len = 0.0;
  const bool graded = net.params.grading.graded();
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0) continue;
    if (graded) {
      // Each length counts times its local scale s (pipe_w0 holds s^(1/3)
      // times beta here: beta stays out of the target, as on a uniform one).
      const std::uint32_t u = net.pipe_p[k], v = net.pipe_q[k];
      const double s = grading_scale(net.params.grading, 0.5 * (w.particles.x[u] + w.particles.x[v]),
                                     0.5 * (w.particles.y[u] + w.particles.y[v]));
      sum_len += pipe_length(w, net, k) * s;
    } else {
      sum_len += pipe_length(w, net, k);
    }
  }
  double w0 = sum_len > 0.0 ? std::cbrt(12.0 * permeability * area / sum_len) : 0.0;
  for (double& v : net.pipe_w0) v *= w0;
  net.params.residual_aperture = w0;
  if (net.params.aperture_force <= 0.0) net.params.aperture_force = mean_pipe_force(w, net);
  // Saturated at zero pressure.
  net.base = net.volume;
  net.mass.assign(net.domain_count(), 0.0);
  net.borehole = domain_at_borehole(w, net);
  if (net.borehole >= 0) net.kind[static_cast<std::size_t>(net.borehole)] = DomainKind::borehole;
  net.initial_mass = 0.0;
  for (double b : net.base) net.initial_mass += b;
  net.injected = net.outflow = net.enclosed = net.at_walls = 0.0;
  update_conductances(w, net);
  update_clusters(net, w.settings.threads, w.settings.grain);
}

void rebuild_fluid_network(const World& w, FluidNetwork& net) {
  const Particles& p = w.particles;
  // Old domains, their boundary half-edges, masses and centroids.
  std::vector<std::uint32_t> old_first = net.first, old_vertex = net.vertex;
  std::vector<double> old_mass = net.mass, old_base = net.base, old_cx = net.cx, old_cy = net.cy;
  std::vector<double> old_volume = net.volume;
  const std::int64_t old_borehole = net.borehole;
  HalfEdgeMap map = assemble(w, net);
  const std::size_t nd = net.domain_count();
  std::vector<double> new_mass(nd, 0.0), new_base(nd, 0.0);
  std::vector<double> from_borehole(nd, 0.0);
  double lost = 0.0, lost_base = 0.0;
  auto lookup = [&](std::uint32_t u, std::uint32_t v) -> std::int64_t {
    auto it = std::lower_bound(map.begin(), map.end(),
                               std::make_pair(half_edge_key(u, v), std::int64_t{-1}));
    return (it != map.end() && it->first == half_edge_key(u, v)) ? it->second : -1;
  };
  // Gives `mass`, `base` of old domain d to the new domains `to`, by volume.
  auto give = [&](std::size_t d, const std::vector<std::int64_t>& to, double share) {
    double vol = 0.0;
    for (std::int64_t f : to) vol += net.volume[static_cast<std::size_t>(f)];
    for (std::int64_t f : to) {
      auto fi = static_cast<std::size_t>(f);
      double frac = share * net.volume[fi] / vol;
      new_mass[fi] += old_mass[d] * frac;
      new_base[fi] += old_base[d] * frac;
      if (static_cast<std::int64_t>(d) == old_borehole) from_borehole[fi] += old_mass[d] * frac + old_base[d] * frac;
    }
  };
  std::vector<std::int64_t> cand;
  for (std::size_t d = 0; d + 1 < old_first.size(); ++d) {
    const std::uint32_t b0 = old_first[d], b1 = old_first[d + 1], n = b1 - b0;
    cand.clear();
    for (std::uint32_t k = 0; k < n; ++k) {
      std::int64_t f = lookup(old_vertex[b0 + k], old_vertex[b0 + next_around(k, n)]);
      if (f >= 0) cand.push_back(f);
    }
    if (cand.empty()) {
      // No boundary edge survived: the new domain containing the old centre.
      for (std::uint32_t k = 0; k < n && cand.empty(); ++k) {
        std::uint32_t v = old_vertex[b0 + k];
        auto it = std::lower_bound(map.begin(), map.end(),
                                   std::make_pair(half_edge_key(v, 0), std::int64_t{-1}));
        for (; it != map.end() && (it->first >> 32) == v; ++it) {
          auto nf = static_cast<std::size_t>(it->second);
          if (point_in_polygon(p, net.vertex.data() + net.first[nf], net.first[nf + 1] - net.first[nf],
                               old_cx[d], old_cy[d])) {
            cand.push_back(it->second);
            break;
          }
        }
      }
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    double vol = 0.0;
    for (std::int64_t f : cand) vol += net.volume[static_cast<std::size_t>(f)];
    // Where the new faces hold less pore space than the old domain had, the
    // rest of it joined the outer region (a pore opened to the boundary).
    const double keep = cand.empty() ? 0.0 : std::min(1.0, vol / old_volume[d]);
    if (keep > 0.0) give(d, cand, keep);
    if (keep >= 1.0) continue;
    if (net.params.drained) {
      // A drained boundary takes that share: outflow.
      lost += old_mass[d] * (1.0 - keep);
      lost_base += old_base[d] * (1.0 - keep);
      continue;
    }
    // Sealed: that share joined the gap between the specimen and the
    // walls, which holds it (the walls are impermeable): it stays in the
    // model, at P = 0, and returns to the pores the gap closes off later.
    // (Pushing it into the neighbouring pores would raise their pressure
    // by K_f times the volume ratio, GPa for a pore's worth.)
    net.at_walls += (old_mass[d] + old_base[d]) * (1.0 - keep);
  }
  // A pore that took nothing was closed off from the outer region (a new
  // contact at the specimen's edge): it starts saturated at P = 0 like the
  // network at build, with fluid from the gap at the walls where it holds
  // some, else taken in from outside (`enclosed`). Left empty it would
  // hold P = -K_f.
  for (std::size_t d = 0; d < nd; ++d) {
    if (new_mass[d] != 0.0 || new_base[d] != 0.0) continue;
    new_base[d] = net.volume[d];
    const double from_gap = std::min(net.at_walls, net.volume[d]);
    net.at_walls -= from_gap;
    net.enclosed += net.volume[d] - from_gap;
  }
  net.mass = std::move(new_mass);
  net.base = std::move(new_base);
  net.outflow += lost + lost_base;
  // The borehole: the pore that holds its centre (the hole is one face as
  // long as its wall has its edges); else the one that took most of its
  // fluid. Injection goes only where the borehole's fluid went.
  net.borehole = domain_at_borehole(w, net);
  if (net.borehole < 0) {
    double best = 0.0;
    for (std::size_t d = 0; d < nd; ++d) {
      if (from_borehole[d] > best) {
        best = from_borehole[d];
        net.borehole = static_cast<std::int64_t>(d);
      }
    }
    if (net.borehole >= 0) net.borehole_relocations += 1;
  }
  if (old_borehole >= 0 && net.borehole < 0) net.borehole_relocations += 1;
  if (net.borehole >= 0) net.kind[static_cast<std::size_t>(net.borehole)] = DomainKind::borehole;
  net.held.clear();  // boundary conditions refer to the old domains
  net.rebuilds += 1;
}

}  // namespace fracmap::engine
