// Fluid network: apertures, pressure clusters, flow (explicit, sub-cycled
// or implicit), injection, pressure forces and the fluid's share of the
// critical step (PHYSICS.md 2).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "engine/contacts.h"
#include "engine/fluid.h"
#include "engine/fluid_graph.h"
#include "engine/parallel.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

// P = K_f (m/V - 1) in the excess form: (base - V) + excess over V.
inline double pressure_of(double base_minus_volume, double excess, double volume, double k,
                          bool cavitation) {
  const double p = k * ((base_minus_volume + excess) / volume);
  return cavitation ? std::max(0.0, p) : p;
}

struct PairState {
  double force = 0.0;    // N, normal compression: contact overlap plus bond compression
  double opening = 0.0;  // m, extension of an intact bond in tension
  double gap = 0.0;      // m, surface gap (< 0: overlap)
  bool bonded = false;   // the pair's bond is intact
};

// The pair's state as the aperture law reads it. The opening of an intact
// bond is its extension since it formed, -fn/k_n (bonds may form across a
// small gap, so the surface gap itself would make the aperture jump by
// that gap when the force changes sign).
PairState pair_state(const World& w, std::uint32_t a, std::uint32_t b, std::int64_t bond) {
  const Particles& p = w.particles;
  PairState s;
  double d = length(p.x[b] - p.x[a], p.y[b] - p.y[a]);
  double ra = p.radius[a], rb = p.radius[b];
  s.gap = d - ra - rb;
  // The contact law's normal force (contacts.h) where the disks overlap.
  double kn = contact_stiffness(ra, rb, w.settings.thickness, w.material.contact_modulus);
  s.force = select(s.gap < 0.0, contact_normal_force(kn, -s.gap), 0.0);
  if (bond >= 0 && w.bonds.intact[static_cast<std::size_t>(bond)]) {
    auto k = static_cast<std::size_t>(bond);
    s.bonded = true;
    double fb = w.bonds.fn[k];
    if (fb < 0.0) s.opening = -fb / w.bonds.stiff_n[k];
    s.force += std::max(0.0, fb);
  }
  return s;
}

bool held_at(const std::vector<double>& held, std::size_t c) {
  return c < held.size() && !std::isnan(held[c]);
}

// Sets every member of cluster c to pressure P; the mass this takes is
// added to `counter` (injected for holds, minus outflow for a drain).
void hold_cluster(FluidNetwork& net, std::size_t c, double pressure, double& counter) {
  const double kf = net.params.bulk_modulus;
  for (std::uint32_t i = net.cluster_first[c]; i < net.cluster_first[c + 1]; ++i) {
    const std::uint32_t d = net.cluster_member[i];
    double target = net.volume[d] * (1.0 + pressure / kf) - net.base[d];
    counter += target - net.mass[d];
    net.mass[d] = target;
  }
}

// Held clusters (permeameter tests) and clusters open to a drained
// boundary (P = 0 through an infinitely conductive pipe).
void apply_holds(FluidNetwork& net) {
  for (std::uint32_t c : net.cluster_fixed) {
    if (held_at(net.cluster_held, c)) {
      hold_cluster(net, c, net.cluster_held[c], net.injected);
    } else if (net.params.drained && net.cluster_outer[c]) {
      double taken = 0.0;
      hold_cluster(net, c, 0.0, taken);
      net.outflow -= taken;
    }
  }
}

void cluster_pressures(FluidNetwork& net) {
  const double kf = net.params.bulk_modulus;
  const bool cav = net.params.cavitation;
  for (std::size_t c = 0; c < net.cluster_count(); ++c) {
    double m = 0.0;
    for (std::uint32_t i = net.cluster_first[c]; i < net.cluster_first[c + 1]; ++i) {
      m += net.mass[net.cluster_member[i]];
    }
    net.cluster_mass[c] = m;
    net.cluster_pressure[c] =
        pressure_of(net.cluster_base_minus_volume[c], m, net.cluster_volume[c], kf, cav);
  }
}

// Moves mass along the finite pipes between clusters by the pressures `pc`.
void move_mass(FluidNetwork& net, const std::vector<double>& pc, double h) {
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    const auto a = static_cast<std::size_t>(net.pipe_a[k]);
    const std::uint32_t ca = net.cluster_of[a];
    if (net.pipe_b[k] >= 0) {
      const auto b = static_cast<std::size_t>(net.pipe_b[k]);
      const std::uint32_t cb = net.cluster_of[b];
      if (ca == cb) continue;
      double f = net.pipe_conductance[k] * (pc[ca] - pc[cb]) * h;
      net.mass[a] -= f;
      net.mass[b] += f;
    } else if (net.params.drained && !net.pipe_open[k]) {
      double f = net.pipe_conductance[k] * pc[ca] * h;
      net.mass[a] -= f;
      net.outflow += f;
    }
  }
}

// Flow over h with pressures from the current masses (explicit step).
void explicit_flow(FluidNetwork& net, double h) {
  apply_holds(net);
  cluster_pressures(net);
  move_mass(net, net.cluster_pressure, h);
}

// Backward-Euler flow over h, one unknown per cluster: solves for the end
// pressures, then moves mass by the pipe fluxes of that solution (exactly
// conservative).
void implicit_flow(FluidNetwork& net, double h, double source) {
  const double kf = net.params.bulk_modulus;
  cluster_pressures(net);
  const std::size_t n = net.cluster_count();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(n + 4 * net.pipe_p.size());
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  std::vector<double> diag(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    diag[c] = net.cluster_volume[c] / kf;
    rhs[static_cast<Eigen::Index>(c)] = net.cluster_base_minus_volume[c] + net.cluster_mass[c];
  }
  const std::int64_t bore =
      net.borehole >= 0 ? std::int64_t{net.cluster_of[static_cast<std::size_t>(net.borehole)]} : std::int64_t{-1};
  if (bore >= 0 && net.params.mode == InjectionMode::rate) rhs[static_cast<Eigen::Index>(bore)] += source * h;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    const std::uint32_t ca = net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])];
    const double c = net.pipe_conductance[k] * h;
    if (net.pipe_b[k] >= 0) {
      const std::uint32_t cb = net.cluster_of[static_cast<std::size_t>(net.pipe_b[k])];
      if (ca == cb) continue;
      diag[ca] += c;
      diag[cb] += c;
      trip.emplace_back(static_cast<int>(ca), static_cast<int>(cb), -c);
      trip.emplace_back(static_cast<int>(cb), static_cast<int>(ca), -c);
    } else if (net.params.drained && !net.pipe_open[k]) {
      diag[ca] += c;
    }
  }
  // Known pressures are Dirichlet rows: held clusters, the borehole in
  // pressure mode, clusters open to a drained boundary.
  std::vector<double> known(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t c = 0; c < n; ++c) {
    if (held_at(net.cluster_held, c)) {
      known[c] = net.cluster_held[c];
    } else if (net.params.drained && net.cluster_outer[c]) {
      known[c] = 0.0;
    }
  }
  if (bore >= 0 && net.params.mode == InjectionMode::pressure) known[static_cast<std::size_t>(bore)] = net.params.pressure;
  std::vector<Eigen::Triplet<double>> kept;
  kept.reserve(trip.size() + n);
  for (const auto& tr : trip) {
    auto r0 = static_cast<std::size_t>(tr.row()), c0 = static_cast<std::size_t>(tr.col());
    if (!std::isnan(known[r0])) continue;
    if (!std::isnan(known[c0])) {
      // Known neighbour pressure moves to the right-hand side.
      rhs[static_cast<Eigen::Index>(r0)] -= tr.value() * known[c0];
      continue;
    }
    kept.push_back(tr);
  }
  trip.swap(kept);
  for (std::size_t c = 0; c < n; ++c) {
    if (!std::isnan(known[c])) {
      trip.emplace_back(static_cast<int>(c), static_cast<int>(c), 1.0);
      rhs[static_cast<Eigen::Index>(c)] = known[c];
    } else {
      trip.emplace_back(static_cast<int>(c), static_cast<int>(c), diag[c]);
    }
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  m.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  Eigen::VectorXd sol = solver.solve(rhs);
  std::vector<double> pres(n);
  for (std::size_t c = 0; c < n; ++c) {
    double v = sol[static_cast<Eigen::Index>(c)];
    pres[c] = net.params.cavitation ? std::max(0.0, v) : v;
  }
  move_mass(net, pres, h);
  net.implicit_steps += 1;
}

void inject(FluidNetwork& net, double h) {
  apply_holds(net);
  if (net.borehole < 0) return;
  auto b = static_cast<std::size_t>(net.borehole);
  if (net.params.mode == InjectionMode::rate) {
    net.mass[b] += net.params.rate * h;
    net.injected += net.params.rate * h;
  } else {
    hold_cluster(net, net.cluster_of[b], net.params.pressure, net.injected);
  }
}

// Every member of a cluster at the cluster's pressure, mass kept exactly
// (the remainder of the round-off goes to the largest member); the
// domains' pressures from their clusters.
void settle_clusters(FluidNetwork& net) {
  const double kf = net.params.bulk_modulus;
  const bool cav = net.params.cavitation;
  for (std::size_t c = 0; c < net.cluster_count(); ++c) {
    const std::uint32_t i0 = net.cluster_first[c], i1 = net.cluster_first[c + 1];
    if (i1 - i0 == 1) {
      const std::uint32_t d = net.cluster_member[i0];
      net.pressure[d] = pressure_of(net.base[d] - net.volume[d], net.mass[d], net.volume[d], kf, cav);
      continue;
    }
    double m = 0.0;
    for (std::uint32_t i = i0; i < i1; ++i) m += net.mass[net.cluster_member[i]];
    const double p = pressure_of(net.cluster_base_minus_volume[c], m, net.cluster_volume[c], kf, false);
    double given = 0.0, largest = -1.0;
    std::uint32_t big = net.cluster_member[i0];
    for (std::uint32_t i = i0; i < i1; ++i) {
      const std::uint32_t d = net.cluster_member[i];
      net.mass[d] = (net.volume[d] - net.base[d]) + net.volume[d] * (p / kf);
      given += net.mass[d];
      if (net.volume[d] > largest) {
        largest = net.volume[d];
        big = d;
      }
    }
    net.mass[big] += m - given;
    const double shown = cav ? std::max(0.0, p) : p;
    for (std::uint32_t i = i0; i < i1; ++i) net.pressure[net.cluster_member[i]] = shown;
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
    if (pr == 0.0) continue;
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

double mean_pipe_force(const World& w, const FluidNetwork& net) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    PairState s = pair_state(w, net.pipe_p[k], net.pipe_q[k], net.pipe_bond[k]);
    if (s.force > 0.0) {
      sum += s.force;
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 1.0;
}

void update_conductances(const World& w, FluidNetwork& net) {
  const double mu = net.params.viscosity;
  const double f0 = net.params.aperture_force;
  const double min_len = 1e-3 * net.params.min_radius;
  const double lost_gap = kOpenEdgeGap * net.params.min_radius;
  std::atomic<bool> lost{false};
  // Each pipe writes only its own slots: parallel and deterministic.
  parallel_for_range(net.pipe_p.size(), w.settings.threads, [&](std::size_t begin, std::size_t end) {
    bool local_lost = false;
    for (std::size_t k = begin; k < end; ++k) {
      PairState s = pair_state(w, net.pipe_p[k], net.pipe_q[k], net.pipe_bond[k]);
      const double w0 = net.pipe_w0[k];
      const bool open = !s.bonded && s.gap > 0.0;
      local_lost |= open && s.gap >= lost_gap;
      double aperture;
      if (open) {
        aperture = w0 + s.gap;  // reported only: an open pair joins its pores
      } else if (s.opening > 0.0) {
        aperture = w0 + s.opening;
      } else {
        aperture = f0 > 0.0 ? w0 * f0 / (s.force + f0) : w0;
      }
      double len = std::max(pipe_length(w, net, k), min_len);
      net.pipe_open[k] = open ? 1 : 0;
      net.pipe_length[k] = len;
      net.pipe_aperture[k] = aperture;
      net.pipe_conductance[k] = aperture * aperture * aperture / (12.0 * mu * len);
    }
    if (local_lost) lost.store(true, std::memory_order_relaxed);
  }, w.settings.grain);
  if (lost.load()) net.open_edge_lost = true;
}

void update_clusters(FluidNetwork& net) {
  const std::size_t nd = net.domain_count();
  std::vector<std::uint32_t>& parent = net.cluster_of;  // union-find first, then ids
  parent.resize(nd);
  for (std::size_t d = 0; d < nd; ++d) parent[d] = static_cast<std::uint32_t>(d);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  };
  bool any_open = false;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (!net.pipe_open[k] || net.pipe_b[k] < 0) continue;
    any_open = true;
    std::uint32_t ra = find(static_cast<std::uint32_t>(net.pipe_a[k]));
    std::uint32_t rb = find(static_cast<std::uint32_t>(net.pipe_b[k]));
    if (ra == rb) continue;
    // The smaller index is the root: ids follow the domains' order.
    if (ra < rb) parent[rb] = ra; else parent[ra] = rb;
  }
  std::size_t nc = nd;
  if (any_open) {
    // A root is the smallest index of its cluster, so it is met first.
    std::vector<std::uint32_t> id(nd, 0);
    nc = 0;
    for (std::size_t d = 0; d < nd; ++d) {
      std::uint32_t r = find(static_cast<std::uint32_t>(d));
      if (r == d) id[d] = static_cast<std::uint32_t>(nc++);
      parent[d] = r;
    }
    for (std::size_t d = 0; d < nd; ++d) parent[d] = id[parent[d]];
  }
  net.cluster_first.assign(nc + 1, 0);
  for (std::size_t d = 0; d < nd; ++d) net.cluster_first[net.cluster_of[d] + 1] += 1;
  for (std::size_t c = 0; c < nc; ++c) net.cluster_first[c + 1] += net.cluster_first[c];
  net.cluster_member.resize(nd);
  {
    std::vector<std::uint32_t> fill(net.cluster_first.begin(), net.cluster_first.end() - 1);
    for (std::size_t d = 0; d < nd; ++d) net.cluster_member[fill[net.cluster_of[d]]++] = static_cast<std::uint32_t>(d);
  }
  net.cluster_volume.assign(nc, 0.0);
  net.cluster_base_minus_volume.assign(nc, 0.0);
  net.cluster_mass.assign(nc, 0.0);
  net.cluster_pressure.assign(nc, 0.0);
  net.cluster_outer.assign(nc, 0);
  for (std::size_t d = 0; d < nd; ++d) {
    const std::uint32_t c = net.cluster_of[d];
    net.cluster_volume[c] += net.volume[d];
    net.cluster_base_minus_volume[c] += net.base[d] - net.volume[d];
  }
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_open[k] && net.pipe_b[k] < 0) net.cluster_outer[net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])]] = 1;
  }
  net.cluster_held.clear();
  for (std::size_t d = 0; d < net.held.size() && d < nd; ++d) {
    if (std::isnan(net.held[d])) continue;
    if (net.cluster_held.empty()) net.cluster_held.assign(nc, std::numeric_limits<double>::quiet_NaN());
    net.cluster_held[net.cluster_of[d]] = net.held[d];
  }
  // The few clusters whose pressure is set, so the substeps visit only them.
  net.cluster_fixed.clear();
  for (std::size_t c = 0; c < nc; ++c) {
    if (held_at(net.cluster_held, c) || (net.params.drained && net.cluster_outer[c])) {
      net.cluster_fixed.push_back(static_cast<std::uint32_t>(c));
    }
  }
}

void add_fluid_stiffness(const FluidNetwork& net, const Particles& p, double thickness,
                         std::vector<double>& kt) {
  const double kf = net.params.bulk_modulus;
  const double t = thickness;
  // Per domain, with the domain's own volume: a cluster's coherent mode
  // (all its walls moving together) is about as stiff as one of its pores.
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    const std::uint32_t* vert = net.vertex.data() + net.first[d];
    const std::uint32_t nv = net.first[d + 1] - net.first[d];
    if (nv == 0) continue;
    // Edge k joins vertices k and k+1; l_in of vertex k is edge k-1, the
    // l_out of the vertex before it.
    double prev = length(p.x[vert[0]] - p.x[vert[nv - 1]], p.y[vert[0]] - p.y[vert[nv - 1]]);
    for (std::uint32_t k = 0; k < nv; ++k) {
      std::uint32_t v = vert[k], x = vert[next_around(k, nv)];
      const double edge = length(p.x[x] - p.x[v], p.y[x] - p.y[v]);
      double lin = std::min(p.radius[v], prev);
      double lout = std::min(p.radius[v], edge);
      double arm = t * (lin + lout);
      kt[v] += kf * arm * arm / net.volume[d];
      prev = edge;
    }
  }
}

bool fluid_step(World& w, FluidNetwork& net, double dt_mech) {
  // The fluid advances every `interval` mechanical steps by their sum; the
  // mechanical volume change over the interval enters through V, so mass
  // stays exact. Topology changes are handled at once.
  net.since += 1;
  const bool rebuild = w.topology_changed() || net.open_edge_lost;
  if (net.since < net.interval && !rebuild) return true;
  const double dt = dt_mech * static_cast<double>(net.since);
  net.since = 0;
  update_geometry(w, net);
  net.fluid_steps += 1;
  if (rebuild) {
    rebuild_fluid_network(w, net);
    w.clear_topology_changed();
    w.compute_timestep();
  }
  update_conductances(w, net);
  update_clusters(net);
  const double kf = net.params.bulk_modulus;
  // Explicit limit: h K_f sum C / V <= 0.9 in every cluster.
  std::vector<double>& csum = net.scratch;  // reused: this runs every step
  csum.assign(net.cluster_count(), 0.0);
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    const std::uint32_t ca = net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])];
    if (net.pipe_b[k] >= 0) {
      const std::uint32_t cb = net.cluster_of[static_cast<std::size_t>(net.pipe_b[k])];
      if (ca == cb) continue;
      csum[ca] += net.pipe_conductance[k];
      csum[cb] += net.pipe_conductance[k];
    } else if (net.params.drained && !net.pipe_open[k]) {
      csum[ca] += net.pipe_conductance[k];
    }
  }
  double rate = 0.0;
  for (std::size_t c = 0; c < net.cluster_count(); ++c) rate = std::max(rate, kf * csum[c] / net.cluster_volume[c]);
  const double h_max = rate > 0.0 ? 0.9 / rate : dt;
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
  settle_clusters(net);
  bool finite = true;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    if (!std::isfinite(net.pressure[d])) finite = false;
  }
  pressure_forces(w, net);
  w.update_fluid_timestep();
  return finite;
}

}  // namespace fracmap::engine
