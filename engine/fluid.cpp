#include "engine/fluid.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "engine/parallel.h"
#include "engine/prefracture.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

constexpr double kPi = 3.141592653589793;

struct Edge {
  std::uint32_t u, v;  // u < v
};

// The planar graph: edges of bonded (intact) or touching pairs, and the
// adjacency of each vertex in counter-clockwise order.
struct Graph {
  std::vector<Edge> edges;
  std::vector<std::uint32_t> start;   // CSR over vertices
  std::vector<std::uint32_t> nbr;     // neighbour of each half-edge
  std::vector<std::uint32_t> twin;    // index of the reverse half-edge
  std::vector<std::int64_t> face;     // face on the left of each half-edge
};

Graph build_graph(const World& w) {
  const Particles& p = w.particles;
  Graph g;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    if (w.bonds.intact[k]) g.edges.push_back({w.bonds.a[k], w.bonds.b[k]});
  }
  for (std::size_t k = 0; k < w.contacts.size(); ++k) {
    if (w.contacts.touching[k]) g.edges.push_back({w.contacts.a[k], w.contacts.b[k]});
  }
  std::sort(g.edges.begin(), g.edges.end(),
            [](const Edge& x, const Edge& y) { return x.u != y.u ? x.u < y.u : x.v < y.v; });
  g.edges.erase(std::unique(g.edges.begin(), g.edges.end(),
                            [](const Edge& x, const Edge& y) { return x.u == y.u && x.v == y.v; }),
                g.edges.end());
  std::size_t n = p.size();
  g.start.assign(n + 1, 0);
  for (const Edge& e : g.edges) {
    g.start[e.u + 1] += 1;
    g.start[e.v + 1] += 1;
  }
  for (std::size_t i = 0; i < n; ++i) g.start[i + 1] += g.start[i];
  g.nbr.resize(g.start[n]);
  std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
  for (const Edge& e : g.edges) {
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

struct Face {
  std::vector<std::uint32_t> verts;
  double area = 0.0;  // signed, m^2
  double cx = 0.0, cy = 0.0;
};

// Owner vertex of every half-edge.
std::vector<std::uint32_t> owners(const Graph& g) {
  std::vector<std::uint32_t> own(g.nbr.size());
  for (std::size_t i = 0; i + 1 < g.start.size(); ++i) {
    for (std::uint32_t h = g.start[i]; h < g.start[i + 1]; ++h) own[h] = static_cast<std::uint32_t>(i);
  }
  return own;
}

void polygon_area(const Particles& p, Face& f) {
  double a = 0.0, sx = 0.0, sy = 0.0;
  std::size_t n = f.verts.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::uint32_t i = f.verts[k], j = f.verts[(k + 1) % n];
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

// Faces of the graph; half-edge -> face index in g.face.
std::vector<Face> trace_faces(const Particles& p, Graph& g) {
  std::vector<std::uint32_t> own = owners(g);
  g.face.assign(g.nbr.size(), -1);
  std::vector<Face> faces;
  for (std::uint32_t h0 = 0; h0 < g.nbr.size(); ++h0) {
    if (g.face[h0] >= 0) continue;
    Face f;
    auto id = static_cast<std::int64_t>(faces.size());
    std::uint32_t h = h0;
    for (std::size_t guard = 0; guard <= g.nbr.size(); ++guard) {
      g.face[h] = id;
      f.verts.push_back(own[h]);
      // h: u -> v. At v take the neighbour just clockwise of u.
      std::uint32_t t = g.twin[h];           // v -> u in v's list
      std::uint32_t v = own[t];
      std::uint32_t deg = g.start[v + 1] - g.start[v];
      std::uint32_t pos = t - g.start[v];
      std::uint32_t nh = g.start[v] + (pos + deg - 1) % deg;
      h = nh;
      if (h == h0) break;
    }
    polygon_area(p, f);
    faces.push_back(std::move(f));
  }
  return faces;
}

bool point_in_polygon(const Particles& p, const std::vector<std::uint32_t>& verts, double x,
                      double y) {
  bool in = false;
  std::size_t n = verts.size();
  for (std::size_t k = 0, m = n - 1; k < n; m = k++) {
    double xi = p.x[verts[k]], yi = p.y[verts[k]], xj = p.x[verts[m]], yj = p.y[verts[m]];
    if (((yi > y) != (yj > y)) && (x < (xj - xi) * (y - yi) / (yj - yi) + xi)) in = !in;
  }
  return in;
}

// Bond of pair (a < b) by binary search (bonds are sorted by (a, b)), or -1.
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

// Directed half-edge key for lookups across rebuilds.
inline std::uint64_t key(std::uint32_t u, std::uint32_t v) {
  return (static_cast<std::uint64_t>(u) << 32) | v;
}

// Volumes (polygon minus disk sectors, floored), areas and centroids.
void update_geometry(const World& w, FluidNetwork& net);

// Builds domains and pipes from the current graph into `net` (pressures
// and masses are left to the caller). Returns the half-edge -> domain map
// as sorted (key, domain) pairs.
std::vector<std::pair<std::uint64_t, std::int64_t>> assemble(const World& w, FluidNetwork& net) {
  const Particles& p = w.particles;
  Graph g = build_graph(w);
  std::vector<Face> faces = trace_faces(p, g);
  std::vector<std::uint32_t> own = owners(g);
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
  std::size_t nd = net.cx.size();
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
    std::uint32_t u = own[h], v = g.nbr[h];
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
    // beta of the band that holds the pipe
    std::ptrdiff_t band = band_of(net.params.bands, net.params.band_origin_x,
                                  net.params.band_origin_y, mx, my);
    if (band >= 0) net.pipe_w0.back() *= net.params.bands[static_cast<std::size_t>(band)].aperture_ratio;
  }
  net.pipe_conductance.assign(net.pipe_p.size(), 0.0);
  net.pipe_length.assign(net.pipe_p.size(), 0.0);
  net.pipe_aperture.assign(net.pipe_p.size(), 0.0);
  update_geometry(w, net);
  std::vector<std::pair<std::uint64_t, std::int64_t>> map;
  map.reserve(g.nbr.size());
  for (std::uint32_t h = 0; h < g.nbr.size(); ++h) {
    std::int64_t d = domain_of[static_cast<std::size_t>(g.face[h])];
    if (d >= 0) map.emplace_back(key(own[h], g.nbr[h]), d);
  }
  std::sort(map.begin(), map.end());
  return map;
}

void find_borehole(const World& w, FluidNetwork& net) {
  net.borehole = -1;
  const Particles& p = w.particles;
  double best = -1.0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    std::vector<std::uint32_t> verts(net.vertex.begin() + net.first[d],
                                     net.vertex.begin() + net.first[d + 1]);
    if (point_in_polygon(p, verts, net.params.borehole_x, net.params.borehole_y) &&
        net.volume[d] > best) {
      best = net.volume[d];
      net.borehole = static_cast<std::int64_t>(d);
    }
  }
  if (net.borehole >= 0) net.kind[static_cast<std::size_t>(net.borehole)] = DomainKind::borehole;
}

inline double pressure_of(double base, double excess, double volume, double k) {
  return std::max(0.0, k * ((base - volume + excess) / volume));
}

// Normal force (compression > 0) of the pair (a, b) with bond `bond`, and
// the opening of an intact bond in tension: its extension since it formed,
// -fn/k_n (bonds may form across a small gap, so the surface gap itself
// would make the aperture jump by that gap when the force changes sign).
void pair_state(const World& w, std::uint32_t a, std::uint32_t b, std::int64_t bond, double& force,
                double& opening) {
  const Particles& p = w.particles;
  double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a];
  double d = std::sqrt(dx * dx + dy * dy);
  double ra = p.radius[a], rb = p.radius[b];
  double gap = d - ra - rb;
  double kn = contact_stiffness(ra, rb, w.settings.thickness, w.material.contact_modulus);
  force = select(gap < 0.0, -gap * kn, 0.0);
  opening = 0.0;
  if (bond >= 0 && w.bonds.intact[static_cast<std::size_t>(bond)]) {
    auto k = static_cast<std::size_t>(bond);
    double fb = w.bonds.fn[k];
    if (fb < 0.0) opening = -fb / w.bonds.stiff_n[k];
    force += std::max(0.0, fb);
  }
}

void update_conductances(const World& w, FluidNetwork& net) {
  const double mu = net.params.viscosity;
  const double f0 = net.params.aperture_force;
  const double min_len = 1e-3 * w.min_radius();
  // Each pipe writes only its own slot: parallel and deterministic.
  parallel_for_range(net.pipe_p.size(), w.settings.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      double force = 0.0, opening = 0.0;
      pair_state(w, net.pipe_p[k], net.pipe_q[k], net.pipe_bond[k], force, opening);
      double w0 = net.pipe_w0[k];
      double aperture =
          opening > 0.0 ? w0 + opening : (f0 > 0.0 ? w0 * f0 / (force + f0) : w0);
      std::size_t a = static_cast<std::size_t>(net.pipe_a[k]);
      double len;
      if (net.pipe_b[k] >= 0) {
        std::size_t b = static_cast<std::size_t>(net.pipe_b[k]);
        len = length(net.cx[a] - net.cx[b], net.cy[a] - net.cy[b]);
      } else {
        const Particles& p = w.particles;
        double mx = 0.5 * (p.x[net.pipe_p[k]] + p.x[net.pipe_q[k]]);
        double my = 0.5 * (p.y[net.pipe_p[k]] + p.y[net.pipe_q[k]]);
        len = 2.0 * length(net.cx[a] - mx, net.cy[a] - my);
      }
      len = std::max(len, min_len);
      net.pipe_length[k] = len;
      net.pipe_aperture[k] = aperture;
      net.pipe_conductance[k] = aperture * aperture * aperture / (12.0 * mu * len);
    }
  }, w.settings.grain);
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

// Flow over h with pressures from the current masses (explicit step).
void hold_pressures(FluidNetwork& net);

void explicit_flow(FluidNetwork& net, double h) {
  const double kf = net.params.bulk_modulus;
  hold_pressures(net);
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    net.pressure[d] = pressure_of(net.base[d], net.mass[d], net.volume[d], kf);
  }
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    std::size_t a = static_cast<std::size_t>(net.pipe_a[k]);
    if (net.pipe_b[k] >= 0) {
      std::size_t b = static_cast<std::size_t>(net.pipe_b[k]);
      double f = net.pipe_conductance[k] * (net.pressure[a] - net.pressure[b]) * h;
      net.mass[a] -= f;
      net.mass[b] += f;
    } else if (net.params.drained) {
      double f = net.pipe_conductance[k] * net.pressure[a] * h;
      net.mass[a] -= f;
      net.outflow += f;
    }
  }
}

// Backward-Euler flow over h: solves for the end pressures, then moves mass
// by the pipe fluxes of that solution (exactly conservative).
void implicit_flow(FluidNetwork& net, double h, double source) {
  const double kf = net.params.bulk_modulus;
  std::size_t n = net.domain_count();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(n + 4 * net.pipe_p.size());
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  std::vector<double> diag(n, 0.0);
  for (std::size_t d = 0; d < n; ++d) {
    diag[d] = net.volume[d] / kf;
    rhs[static_cast<Eigen::Index>(d)] = (net.base[d] - net.volume[d]) + net.mass[d];
  }
  if (net.borehole >= 0 && net.params.mode == InjectionMode::rate) {
    rhs[static_cast<Eigen::Index>(net.borehole)] += source * h;
  }
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    std::size_t a = static_cast<std::size_t>(net.pipe_a[k]);
    double c = net.pipe_conductance[k] * h;
    if (net.pipe_b[k] >= 0) {
      std::size_t b = static_cast<std::size_t>(net.pipe_b[k]);
      diag[a] += c;
      diag[b] += c;
      trip.emplace_back(static_cast<int>(a), static_cast<int>(b), -c);
      trip.emplace_back(static_cast<int>(b), static_cast<int>(a), -c);
    } else if (net.params.drained) {
      diag[a] += c;
    }
  }
  // Held pressures (and the borehole in pressure mode) are Dirichlet rows.
  std::vector<std::uint8_t> dirichlet(n, 0);
  for (std::size_t d = 0; d < net.held.size() && d < n; ++d) {
    if (!std::isnan(net.held[d])) dirichlet[d] = 1;
  }
  if (net.borehole >= 0 && net.params.mode == InjectionMode::pressure) {
    dirichlet[static_cast<std::size_t>(net.borehole)] = 1;
  }
  std::vector<Eigen::Triplet<double>> kept;
  kept.reserve(trip.size() + n);
  for (const auto& tr : trip) {
    auto r0 = static_cast<std::size_t>(tr.row()), c0 = static_cast<std::size_t>(tr.col());
    if (dirichlet[r0]) continue;
    if (dirichlet[c0]) {
      // Known neighbour pressure moves to the right-hand side.
      double known = c0 < net.held.size() && !std::isnan(net.held[c0]) ? net.held[c0] : net.params.pressure;
      rhs[static_cast<Eigen::Index>(r0)] -= tr.value() * known;
      continue;
    }
    kept.push_back(tr);
  }
  trip.swap(kept);
  for (std::size_t d = 0; d < n; ++d) {
    if (dirichlet[d]) {
      double known = d < net.held.size() && !std::isnan(net.held[d]) ? net.held[d] : net.params.pressure;
      trip.emplace_back(static_cast<int>(d), static_cast<int>(d), 1.0);
      rhs[static_cast<Eigen::Index>(d)] = known;
    } else {
      trip.emplace_back(static_cast<int>(d), static_cast<int>(d), diag[d]);
    }
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  m.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  Eigen::VectorXd sol = solver.solve(rhs);
  std::vector<double> pres(n);
  for (std::size_t d = 0; d < n; ++d) pres[d] = std::max(0.0, sol[static_cast<Eigen::Index>(d)]);
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    std::size_t a = static_cast<std::size_t>(net.pipe_a[k]);
    if (net.pipe_b[k] >= 0) {
      std::size_t b = static_cast<std::size_t>(net.pipe_b[k]);
      double f = net.pipe_conductance[k] * (pres[a] - pres[b]) * h;
      net.mass[a] -= f;
      net.mass[b] += f;
    } else if (net.params.drained) {
      double f = net.pipe_conductance[k] * pres[a] * h;
      net.mass[a] -= f;
      net.outflow += f;
    }
  }
  net.implicit_steps += 1;
}

void hold_pressures(FluidNetwork& net) {
  for (std::size_t d = 0; d < net.held.size() && d < net.domain_count(); ++d) {
    if (std::isnan(net.held[d])) continue;
    double target = net.volume[d] * (1.0 + net.held[d] / net.params.bulk_modulus) - net.base[d];
    net.injected += target - net.mass[d];
    net.mass[d] = target;
  }
}

void inject(FluidNetwork& net, double h) {
  hold_pressures(net);
  if (net.borehole < 0) return;
  auto b = static_cast<std::size_t>(net.borehole);
  if (net.params.mode == InjectionMode::rate) {
    net.mass[b] += net.params.rate * h;
    net.injected += net.params.rate * h;
  } else {
    double target = net.volume[b] * (1.0 + net.params.pressure / net.params.bulk_modulus) - net.base[b];
    net.injected += target - net.mass[b];
    net.mass[b] = target;
  }
}

// Pressure forces on the particles bounding each domain.
void pressure_forces(World& w, FluidNetwork& net) {
  Particles& p = w.particles;
  std::fill(p.ext_fx.begin(), p.ext_fx.end(), 0.0);
  std::fill(p.ext_fy.begin(), p.ext_fy.end(), 0.0);
  const double t = w.settings.thickness;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    double pr = net.pressure[d];
    if (pr <= 0.0) continue;
    std::uint32_t b0 = net.first[d], b1 = net.first[d + 1];
    std::uint32_t n = b1 - b0;
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t v = net.vertex[b0 + k], wv = net.vertex[b0 + next_around(k, n)];
      double ex = p.x[wv] - p.x[v], ey = p.y[wv] - p.y[v];
      double len = std::sqrt(ex * ex + ey * ey);
      if (!(len > 0.0)) continue;
      ex /= len;
      ey /= len;
      // Outward normal of a counter-clockwise boundary: the right side.
      double nx = ey, ny = -ex;
      double gap = len - p.radius[v] - p.radius[wv];
      double lv = std::clamp(p.radius[v] + 0.5 * gap, 0.0, len);
      double lw = len - lv;
      p.ext_fx[v] += pr * t * lv * nx;
      p.ext_fy[v] += pr * t * lv * ny;
      p.ext_fx[wv] += pr * t * lw * nx;
      p.ext_fy[wv] += pr * t * lw * ny;
    }
  }
}

}  // namespace

double FluidNetwork::total_mass() const {
  double s = 0.0, e = 0.0;
  for (double m : base) s += m;
  for (double m : mass) e += m;
  return s + e;
}

double FluidNetwork::mass_balance_error() const {
  // Stored change = excess + base moved out at rebuilds (counted in outflow).
  double base_now = 0.0, stored = 0.0;
  for (double m : base) base_now += m;
  for (double m : mass) stored += m;
  stored += base_now - initial_mass;
  double net_in = injected - outflow;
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
    if (pipe_b[k] < 0) continue;
    std::size_t a = static_cast<std::size_t>(pipe_a[k]), b = static_cast<std::size_t>(pipe_b[k]);
    double dx = cx[b] - cx[a], dy = cy[b] - cy[a];
    double len = length(dx, dy);
    if (!(len > 0.0)) continue;
    double c = along_x ? dx / len : dy / len;
    // conductance * 12 mu L = w^3
    double w3 = pipe_conductance[k] * 12.0 * params.viscosity * len;
    s += len * w3 * c * c;
  }
  return area_total > 0.0 ? s / (12.0 * area_total) : 0.0;
}

double FluidNetwork::formula_permeability() const {
  double area_total = network_area();
  double s = 0.0;
  for (std::size_t k = 0; k < pipe_p.size(); ++k) {
    if (pipe_b[k] < 0) continue;
    double wk = pipe_aperture[k];
    s += pipe_length[k] * wk * wk * wk;
  }
  return area_total > 0.0 ? s / (12.0 * area_total) : 0.0;
}

void build_fluid_network(const World& w, double permeability, FluidNetwork& net) {
  const double rmin = w.min_radius();
  net.params.volume_floor = 1e-3 * kPi * rmin * rmin * w.settings.thickness;
  net.params.residual_aperture = 1.0;  // provisional: lengths first
  assemble(w, net);
  update_geometry(w, net);
  // Residual aperture from the target permeability (isotropic 2D network).
  double area = net.network_area();
  double sum_len = 0.0;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0) continue;
    std::size_t a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
    sum_len += length(net.cx[a] - net.cx[b], net.cy[a] - net.cy[b]);
  }
  double w0 = sum_len > 0.0 ? std::cbrt(24.0 * permeability * area / sum_len) : 0.0;
  for (double& v : net.pipe_w0) v *= w0;
  net.params.residual_aperture = w0;
  if (net.params.aperture_force <= 0.0) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < w.contacts.size(); ++k) {
      if (w.contacts.touching[k]) {
        sum += w.contacts.fn[k];
        ++count;
      }
    }
    net.params.aperture_force = count ? sum / static_cast<double>(count) : 1.0;
  }
  // Saturated at zero pressure.
  net.base = net.volume;
  net.mass.assign(net.domain_count(), 0.0);
  find_borehole(w, net);
  net.initial_mass = 0.0;
  for (double b : net.base) net.initial_mass += b;
  net.injected = net.outflow = 0.0;
  update_conductances(w, net);
}

void rebuild_fluid_network(const World& w, FluidNetwork& net) {
  const Particles& p = w.particles;
  // Old domains, their boundary half-edges, masses and centroids.
  std::vector<std::uint32_t> old_first = net.first, old_vertex = net.vertex;
  std::vector<double> old_mass = net.mass, old_base = net.base, old_cx = net.cx, old_cy = net.cy;
  std::vector<double> old_volume = net.volume;
  std::int64_t old_borehole = net.borehole;
  std::vector<std::pair<std::uint64_t, std::int64_t>> map = assemble(w, net);
  std::size_t nd = net.domain_count();
  std::vector<double> new_mass(nd, 0.0), new_base(nd, 0.0);
  std::vector<double> from_borehole(nd, 0.0);
  double lost = 0.0, lost_base = 0.0;
  auto lookup = [&](std::uint32_t u, std::uint32_t v) -> std::int64_t {
    auto it = std::lower_bound(map.begin(), map.end(), std::make_pair(key(u, v), std::int64_t{-1}));
    return (it != map.end() && it->first == key(u, v)) ? it->second : -1;
  };
  std::vector<std::int64_t> cand;
  for (std::size_t d = 0; d + 1 < old_first.size(); ++d) {
    std::uint32_t b0 = old_first[d], b1 = old_first[d + 1], n = b1 - b0;
    cand.clear();
    for (std::uint32_t k = 0; k < n; ++k) {
      std::int64_t f = lookup(old_vertex[b0 + k], old_vertex[b0 + (k + 1) % n]);
      if (f >= 0) cand.push_back(f);
    }
    if (cand.empty()) {
      // No boundary edge survived: the new domain containing the old centre.
      for (std::uint32_t k = 0; k < n && cand.empty(); ++k) {
        std::uint32_t v = old_vertex[b0 + k];
        for (std::size_t e = 0; e < map.size(); ++e) {
          if ((map[e].first >> 32) != v) continue;
          std::size_t nf = static_cast<std::size_t>(map[e].second);
          std::vector<std::uint32_t> verts(net.vertex.begin() + net.first[nf],
                                           net.vertex.begin() + net.first[nf + 1]);
          if (point_in_polygon(p, verts, old_cx[d], old_cy[d])) {
            cand.push_back(map[e].second);
            break;
          }
        }
      }
    }
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    if (cand.empty()) {
      lost += old_mass[d];  // opened to the outer boundary
      lost_base += old_base[d];
      continue;
    }
    double vol = 0.0;
    for (std::int64_t f : cand) vol += net.volume[static_cast<std::size_t>(f)];
    // Where the new faces hold less pore space than the old domain had, the
    // rest of it joined the outer region (a fracture opened to the
    // boundary): that share of the fluid leaves as outflow. Without this a
    // sliver face could receive a whole pore's fluid at a huge pressure.
    double keep = std::min(1.0, vol / old_volume[d]);
    if (keep < 1.0) {
      lost += old_mass[d] * (1.0 - keep);
      lost_base += old_base[d] * (1.0 - keep);
    }
    for (std::int64_t f : cand) {
      auto fi = static_cast<std::size_t>(f);
      double frac = keep * net.volume[fi] / vol;
      double share = old_mass[d] * frac;
      new_mass[fi] += share;
      new_base[fi] += old_base[d] * frac;
      if (static_cast<std::int64_t>(d) == old_borehole) from_borehole[fi] += share;
    }
  }
  // New pore space that received nothing starts empty (P = 0, cavitated).
  net.mass = new_mass;
  net.base = new_base;
  net.outflow += lost + lost_base;
  net.borehole = -1;
  double best = 0.0;
  for (std::size_t d = 0; d < nd; ++d) {
    if (from_borehole[d] > best) {
      best = from_borehole[d];
      net.borehole = static_cast<std::int64_t>(d);
    }
  }
  if (net.borehole < 0) find_borehole(w, net);
  if (net.borehole >= 0) net.kind[static_cast<std::size_t>(net.borehole)] = DomainKind::borehole;
  for (std::size_t d = 0; d < nd; ++d) {
    net.pressure[d] = pressure_of(net.base[d], net.mass[d], net.volume[d], net.params.bulk_modulus);
  }
  net.held.clear();  // boundary conditions refer to the old domains
  net.rebuilds += 1;
}

bool fluid_step(World& w, FluidNetwork& net, double dt_mech) {
  // The fluid advances every `interval` mechanical steps by their sum; the
  // mechanical volume change over the interval enters through V, so mass
  // stays exact. Topology changes are handled at once.
  net.since += 1;
  if (net.since < net.interval && !w.topology_changed()) return true;
  const double dt = dt_mech * static_cast<double>(net.since);
  net.since = 0;
  update_geometry(w, net);
  net.fluid_steps += 1;
  if (w.topology_changed()) {
    rebuild_fluid_network(w, net);
    w.clear_topology_changed();
    w.compute_timestep();
  }
  update_conductances(w, net);
  const double kf = net.params.bulk_modulus;
  // Explicit limit: h K_f sum C / V <= 0.9 in every domain.
  std::vector<double>& csum = net.scratch;  // reused: this runs every step
  csum.assign(net.domain_count(), 0.0);
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    csum[static_cast<std::size_t>(net.pipe_a[k])] += net.pipe_conductance[k];
    if (net.pipe_b[k] >= 0) csum[static_cast<std::size_t>(net.pipe_b[k])] += net.pipe_conductance[k];
  }
  double rate = 0.0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) rate = std::max(rate, kf * csum[d] / net.volume[d]);
  double h_max = rate > 0.0 ? 0.9 / rate : dt;
  if (dt <= h_max) {
    explicit_flow(net, dt);
    inject(net, dt);
    net.explicit_substeps += 1;
  } else if (dt <= 64.0 * h_max) {  // cheaper than a sparse solve up to ~64 substeps (measured)
    auto n = static_cast<int>(std::ceil(dt / h_max));
    double h = dt / n;
    for (int s = 0; s < n; ++s) {
      explicit_flow(net, h);
      inject(net, h);
    }
    net.explicit_substeps += static_cast<std::uint64_t>(n);
  } else {
    implicit_flow(net, dt, net.params.rate);
    inject(net, dt);
  }
  bool finite = true;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    net.pressure[d] = pressure_of(net.base[d], net.mass[d], net.volume[d], kf);
    if (!std::isfinite(net.pressure[d])) finite = false;
  }
  pressure_forces(w, net);
  w.update_fluid_timestep();
  return finite;
}

}  // namespace fracmap::engine
