// Fluid network: the pairs' apertures and the pipes' conductances, and the
// pressure clusters that open pipes join (PHYSICS.md 2).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/contacts.h"
#include "engine/fluid.h"
#include "engine/fluid_graph.h"
#include "engine/parallel.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

struct PairState {
  double force = 0.0;    // N, normal compression: contact overlap plus bond compression
  double opening = 0.0;  // m, extension of an intact bond in tension
  double gap = 0.0;      // m, surface gap (< 0: overlap)
  bool bonded = false;   // the pair's bond is intact
};

// The slot of pair (a, b) in the contact list when it is a joint pair, else -1.
std::int64_t joint_slot(const Contacts& c, std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  if (c.joint.empty() || a + 1 >= c.first_a.size()) return -1;
  for (std::uint32_t k = c.first_a[a]; k < c.first_a[a + 1]; ++k) {
    if (c.b[k] == b) return c.joint[k] >= 0 ? static_cast<std::int64_t>(k) : -1;
  }
  return -1;
}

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
  // A smooth-joint pair (joints.h) is pressed and opened along the joint's
  // normal: its contact force and its opening are the joint's, not the
  // disks' overlap (a pair sliding along the joint overlaps more or less
  // without being pressed more or less).
  const std::int64_t slot = w.joints().empty() ? -1 : joint_slot(w.contacts, a, b);
  if (slot >= 0) {
    const auto k = static_cast<std::size_t>(slot);
    s.force = w.contacts.fn[k];
    if (w.contacts.touching[k]) s.gap = -w.contacts.un[k];
  }
  if (bond >= 0 && w.bonds.intact[static_cast<std::size_t>(bond)]) {
    auto k = static_cast<std::size_t>(bond);
    s.bonded = true;
    double fb = w.bonds.fn[k];
    if (fb < 0.0) s.opening = -fb / w.bonds.stiff_n[k];
    s.force += std::max(0.0, fb);
  }
  return s;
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

namespace {

// Sums of volume and of (base - V) per cluster, members ascending.
void cluster_sums(FluidNetwork& net, int threads, std::size_t grain) {
  parallel_for_range(net.cluster_count(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      double v = 0.0, bmv = 0.0;
      for (std::uint32_t i = net.cluster_first[c]; i < net.cluster_first[c + 1]; ++i) {
        const std::uint32_t d = net.cluster_member[i];
        v += net.volume[d];
        bmv += net.base[d] - net.volume[d];
      }
      net.cluster_volume[c] = v;
      net.cluster_base_minus_volume[c] = bmv;
    }
  }, grain);
}

// Bitwise equality, so NaN holds compare equal to themselves.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

void update_clusters(FluidNetwork& net, int threads, std::size_t grain) {
    const std::size_t nd = net.domain_count();
  if (!net.grouping_stale && net.grouped_open == net.pipe_open && same_bits(net.grouped_held, net.held)) {
    // Same grouping: only the volumes moved (cluster_mass and
    // cluster_pressure are work arrays the flow writes before it reads them).
    cluster_sums(net, threads, grain);
    return;
  }
  net.grouping_stale = false;
  net.grouped_open = net.pipe_open;
  net.grouped_held = net.held;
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
  cluster_sums(net, threads, grain);
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_open[k] && net.pipe_b[k] < 0) net.cluster_outer[net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])]] = 1;
  }
  net.cluster_held.clear();
  for (std::size_t d = 0; d < net.held.size() && d < nd; ++d) {
    if (std::isnan(net.held[d])) continue;
    if (net.cluster_held.empty()) net.cluster_held.assign(nc, std::numeric_limits<double>::quiet_NaN());
    net.cluster_held[net.cluster_of[d]] = net.held[d];
  }
  // Each cluster's leaving pipes, ascending (a counting sort by cluster).
  {
    const bool drained = net.params.drained;
    std::vector<std::uint32_t>& first = net.cluster_pipe_first;
    first.assign(nc + 1, 0);
    auto leaving = [&](std::size_t k, auto&& add) {
      const std::uint32_t ca = net.cluster_of[static_cast<std::size_t>(net.pipe_a[k])];
      if (net.pipe_b[k] >= 0) {
        const std::uint32_t cb = net.cluster_of[static_cast<std::size_t>(net.pipe_b[k])];
        if (ca == cb) return;
        add(ca);
        add(cb);
      } else if (drained && !net.pipe_open[k]) {
        add(ca);
      }
    };
    for (std::size_t k = 0; k < net.pipe_p.size(); ++k) leaving(k, [&](std::uint32_t c) { first[c + 1] += 1; });
    for (std::size_t c = 0; c < nc; ++c) first[c + 1] += first[c];
    net.cluster_pipe.resize(first[nc]);
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
      leaving(k, [&](std::uint32_t c) { net.cluster_pipe[fill[c]++] = static_cast<std::uint32_t>(k); });
    }
  }
  // The few clusters whose pressure is set, so the substeps visit only them.
  net.cluster_fixed.clear();
  for (std::size_t c = 0; c < nc; ++c) {
    if (net.cluster_is_held(c) || (net.params.drained && net.cluster_outer[c])) {
      net.cluster_fixed.push_back(static_cast<std::uint32_t>(c));
    }
  }
}

}  // namespace fracmap::engine
