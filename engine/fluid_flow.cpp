// Fluid network: flow between pressure clusters (explicit, sub-cycled or
// implicit), injection, and the fluid step that runs the stages
// (PHYSICS.md 2). Apertures and clusters: fluid_clusters.cpp; pressure
// forces and the fluid's stiffness: fluid_forces.cpp.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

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
    if (net.cluster_is_held(c)) {
      hold_cluster(net, c, net.cluster_held[c], net.injected);
    } else if (net.params.drained && net.cluster_outer[c]) {
      double taken = 0.0;
      hold_cluster(net, c, 0.0, taken);
      net.outflow -= taken;
    }
  }
}

// Loop width of the fluid stages: the world's threads and grain.
struct Split {
  int threads = 1;
  std::size_t grain = kGrain;
};

void cluster_pressures(FluidNetwork& net, Split sp) {
  const double kf = net.params.bulk_modulus;
  const bool cav = net.params.cavitation;
  // Each cluster writes only its own slots.
  parallel_for_range(net.cluster_count(), sp.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      double m = 0.0;
      for (std::uint32_t i = net.cluster_first[c]; i < net.cluster_first[c + 1]; ++i) {
        m += net.mass[net.cluster_member[i]];
      }
      net.cluster_mass[c] = m;
      net.cluster_pressure[c] =
          pressure_of(net.cluster_base_minus_volume[c], m, net.cluster_volume[c], kf, cav);
    }
  }, sp.grain);
}

// The mass pipe k moves over h by the cluster pressures `pc`, from its
// domain a to b (to the boundary where pipe_b is -1) into f; false for a
// pipe inside one cluster, or to a sealed boundary or through an open edge
// (the clusters and holds see to those).
inline bool pipe_flux(const FluidNetwork& net, const std::vector<double>& pc, double h,
                      std::size_t k, double& f) {
  const std::uint32_t ca = net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])];
  if (net.pipe_b[k] >= 0) {
    const std::uint32_t cb = net.cluster_of[static_cast<std::size_t>(net.pipe_b[k])];
    if (ca == cb) return false;
    f = net.pipe_conductance[k] * (pc[ca] - pc[cb]) * h;
    return true;
  }
  if (!net.params.drained || net.pipe_open[k]) return false;
  f = net.pipe_conductance[k] * pc[ca] * h;
  return true;
}

// Moves mass along the finite pipes between clusters by the pressures `pc`.
// One thread: pipe by pipe. More: each pipe's flux (parallel), then per
// domain over its pipes in ascending order (parallel), so each mass takes
// the additions of the serial loop in its order. A pipe that carries
// nothing holds +0.0, which leaves a mass as it was (a mass of exactly -0.0
// aside).
void move_mass(FluidNetwork& net, const std::vector<double>& pc, double h, Split sp) {
  double f = 0.0;
  if (sp.threads <= 1) {
    // Without the gather's second pass.
    for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
      if (!pipe_flux(net, pc, h, k, f)) continue;
      net.mass[static_cast<std::size_t>(net.pipe_a[k])] -= f;
      if (net.pipe_b[k] >= 0) {
        net.mass[static_cast<std::size_t>(net.pipe_b[k])] += f;
      } else {
        net.outflow += f;
      }
    }
    return;
  }
  parallel_for_range(net.pipe_p.size(), sp.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      double fk = 0.0;
      net.pipe_flux[k] = pipe_flux(net, pc, h, k, fk) ? fk : 0.0;
    }
  }, sp.grain);
  parallel_for_range(net.domain_count(), sp.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t d = begin; d < end; ++d) {
      double m = net.mass[d];
      for (std::uint32_t i = net.domain_pipe_first[d]; i < net.domain_pipe_first[d + 1]; ++i) {
        const std::uint32_t k = net.domain_pipe[i];
        if (static_cast<std::size_t>(net.pipe_a[k]) == d) {
          m -= net.pipe_flux[k];
        } else {
          m += net.pipe_flux[k];
        }
      }
      net.mass[d] = m;
    }
  }, sp.grain);
  if (!net.params.drained) return;
  for (std::uint32_t k : net.outer_pipes) net.outflow += net.pipe_flux[k];
}

// Flow over h with pressures from the current masses (explicit step).
void explicit_flow(FluidNetwork& net, double h, Split sp) {
  apply_holds(net);
  cluster_pressures(net, sp);
  move_mass(net, net.cluster_pressure, h, sp);
}

// Backward-Euler flow over h, one unknown per cluster: solves for the end
// pressures, then moves mass by the pipe fluxes of that solution (exactly
// conservative).
// The sparse solve is serial (Eigen's SimplicialLDLT).
void implicit_flow(FluidNetwork& net, double h, double source, Split sp) {
  const double kf = net.params.bulk_modulus;
  cluster_pressures(net, sp);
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
    if (net.cluster_is_held(c)) {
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
  move_mass(net, pres, h, sp);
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

// Every member of cluster c at the cluster's pressure, mass kept exactly
// (the remainder of the round-off goes to the largest member); the
// members' pressures from it. False when the pressure is not finite.
bool settle_cluster(FluidNetwork& net, std::size_t c) {
  const double kf = net.params.bulk_modulus;
  const bool cav = net.params.cavitation;
  const std::uint32_t i0 = net.cluster_first[c], i1 = net.cluster_first[c + 1];
  if (i1 - i0 == 1) {
    const std::uint32_t d = net.cluster_member[i0];
    net.pressure[d] = pressure_of(net.base[d] - net.volume[d], net.mass[d], net.volume[d], kf, cav);
    return std::isfinite(net.pressure[d]);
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
  return std::isfinite(shown);
}

// settle_cluster on every cluster; each writes only its members' slots.
bool settle_clusters(FluidNetwork& net, Split sp) {
  std::atomic<bool> finite{true};
  parallel_for_range(net.cluster_count(), sp.threads, [&](std::size_t begin, std::size_t end) {
    bool local = true;
    for (std::size_t c = begin; c < end; ++c) local &= settle_cluster(net, c);
    if (!local) finite.store(false, std::memory_order_relaxed);
  }, sp.grain);
  return finite.load();
}

// Sum of the finite pipe conductances leaving each cluster, over its
// leaving pipes in ascending order: the additions of a serial loop over
// pipes.
void cluster_conductance(const FluidNetwork& net, std::vector<double>& csum, Split sp) {
  parallel_for_range(net.cluster_count(), sp.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      double s = 0.0;
      for (std::uint32_t i = net.cluster_pipe_first[c]; i < net.cluster_pipe_first[c + 1]; ++i) {
        s += net.pipe_conductance[net.cluster_pipe[i]];
      }
      csum[c] = s;
    }
  }, sp.grain);
}

}  // namespace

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
  // The per-cluster and per-pipe loops of flow do a few flops per item:
  // split at eight times the grain, or the tasks' start and join cost more
  // than they save (measured, decision 0029).
  const Split sp{w.settings.threads, 8 * w.settings.grain};
  update_conductances(w, net);
  update_clusters(net, sp.threads, sp.grain);
  const double kf = net.params.bulk_modulus;
  // Explicit limit: h K_f sum C / V <= 0.9 in every cluster.
  std::vector<double>& csum = net.scratch;  // reused: this runs every step
  csum.resize(net.cluster_count());  // every entry written below
  cluster_conductance(net, csum, sp);
  double rate = 0.0;
  for (std::size_t c = 0; c < net.cluster_count(); ++c) rate = std::max(rate, kf * csum[c] / net.cluster_volume[c]);
  const double h_max = rate > 0.0 ? 0.9 / rate : dt;
  if (dt <= h_max) {
    explicit_flow(net, dt, sp);
    inject(net, dt);
    net.explicit_substeps += 1;
  } else if (dt <= 64.0 * h_max) {  // cheaper than a sparse solve up to ~64 substeps (measured)
    auto n = static_cast<int>(std::ceil(dt / h_max));
    double h = dt / n;
    for (int s = 0; s < n; ++s) {
      explicit_flow(net, h, sp);
      inject(net, h);
    }
    net.explicit_substeps += static_cast<std::uint64_t>(n);
  } else {
    implicit_flow(net, dt, net.params.rate, sp);
    inject(net, dt);
  }
  const bool finite = settle_clusters(net, sp);
  pressure_forces(w, net);
  w.update_fluid_timestep();
  return finite;
}

}  // namespace fracmap::engine
