#include "engine/genesis.h"

#include <algorithm>
#include <cmath>

#include "engine/grading.h"
#include "engine/random.h"

namespace fracmap::engine {

namespace {

constexpr double kPi = 3.141592653589793;

// Random streams of genesis (independent by construction).
enum Stream : std::uint64_t {
  kRadius = 1,
  kPlacement = 2,
  kTensile = 3,
  kShear = 4,
  kGradedPlacement = 5
};

double mean_square_radius(double rmin, double rmax) {
  if (rmax - rmin < 1e-15 * rmax) return rmin * rmin;
  return (rmax * rmax * rmax - rmin * rmin * rmin) / (3.0 * (rmax - rmin));
}

// Normal sample (mean, std) truncated below at 10% of the mean by
// resampling, so no bond is born without strength.
double strength_sample(const CounterRng& rng, std::uint64_t k, double mean, double std) {
  for (std::uint64_t j = 0; j < 64; ++j) {
    double v = mean + std * rng.normal(k * 64 + j);
    if (v >= 0.1 * mean) return v;
  }
  return 0.1 * mean;
}

// The placement's cell grid (cells of the largest diameter): whether a disk
// fits at a spot without overlap, and the disks placed so far.
struct PlacementGrid {
  double cell;
  std::int64_t nx, ny;
  std::vector<std::vector<std::uint32_t>> cells;
  PlacementGrid(double width, double height, double cell_size)
      : cell(cell_size),
        nx(static_cast<std::int64_t>(width / cell_size) + 1),
        ny(static_cast<std::int64_t>(height / cell_size) + 1),
        cells(static_cast<std::size_t>(nx * ny)) {}
  std::int64_t ix(double x) const { return std::min(static_cast<std::int64_t>(x / cell), nx - 1); }
  std::int64_t iy(double y) const { return std::min(static_cast<std::int64_t>(y / cell), ny - 1); }
  bool free(const Particles& p, double px, double py, double r) const {
    const std::int64_t cx = ix(px), cy = iy(py);
    for (std::int64_t gy = std::max<std::int64_t>(0, cy - 1); gy <= std::min(ny - 1, cy + 1); ++gy) {
      for (std::int64_t gx = std::max<std::int64_t>(0, cx - 1); gx <= std::min(nx - 1, cx + 1); ++gx) {
        for (std::uint32_t j : cells[static_cast<std::size_t>(gy * nx + gx)]) {
          double dx = p.x[j] - px, dy = p.y[j] - py, reach = p.radius[j] + r;
          if (dx * dx + dy * dy < reach * reach) return false;
        }
      }
    }
    return true;
  }
  void add(Particles& p, double px, double py, double r) {
    std::size_t id = p.add(px, py, r);
    cells[static_cast<std::size_t>(iy(py) * nx + ix(px))].push_back(static_cast<std::uint32_t>(id));
  }
};

// Random sequential addition of disks without overlap on a cell grid.
void place_without_overlap(World& w, const std::vector<double>& radius, double width,
                           double height, const CounterRng& rng) {
  double rmax = 0.0;
  for (double r : radius) rmax = std::max(rmax, r);
  PlacementGrid grid(width, height, 2.0 * rmax);
  Particles& p = w.particles;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    double r = radius[i];
    double px = 0.0, py = 0.0;
    for (std::uint64_t k = 0; k < 512; ++k) {
      std::uint64_t c = (static_cast<std::uint64_t>(i) << 10) + 2 * k;
      px = r + (width - 2.0 * r) * rng.uniform(c);
      py = r + (height - 2.0 * r) * rng.uniform(c + 1);
      if (grid.free(p, px, py, r)) break;
    }
    grid.add(p, px, py, r);
  }
}

// Random sequential addition on a graded specimen: disk i has the unit radius
// unit[i] in [r_min, r_g r_min] times s0 times the local scale at the spot it
// lands on. Spots are drawn with density 1/scale^2 (rejection), so the number
// of disks per area follows the local grain size; the cell grid is sized by
// the largest disk.
void place_graded(World& w, const std::vector<double>& unit, double s0, const Grading& g,
                  double width, double height, const CounterRng& rng) {
  double umax = 0.0;
  for (double u : unit) umax = std::max(umax, u);
  PlacementGrid grid(width, height, 2.0 * umax * s0 * g.ratio);
  Particles& p = w.particles;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    double px = 0.5 * width, py = 0.5 * height, r = unit[i] * s0;
    std::uint64_t c = static_cast<std::uint64_t>(i) << 17;
    for (std::uint64_t k = 0; k < 512; ++k) {
      // A spot inside the box with density 1/scale^2 (at most 64 draws,
      // then the last one, pulled inside).
      for (std::uint64_t j = 0; j < 64; ++j) {
        px = width * rng.uniform(c);
        py = height * rng.uniform(c + 1);
        const double scale = grading_scale(g, px, py);
        const bool accept = rng.uniform(c + 2) * scale * scale < 1.0;
        c += 3;
        r = unit[i] * s0 * scale;
        const bool inside = px >= r && px <= width - r && py >= r && py <= height - r;
        if (inside && accept) break;
      }
      px = std::clamp(px, r, width - r);
      py = std::clamp(py, r, height - r);
      if (grid.free(p, px, py, r)) break;
    }
    grid.add(p, px, py, r);
  }
}

// Integral of 1/scale^2 over the box, m^2: the area a uniform specimen of
// the fine size would fill with the same number of disks. Midpoint rule on
// cells no larger than r_min and a tenth of the transition.
double graded_equivalent_area(const SpecimenSpec& spec) {
  const Grading& g = spec.grading;
  double h = spec.radius_min;
  if (g.transition > 0.0) h = std::min(h, 0.1 * g.transition);
  const auto cells = [&](double len) {
    return static_cast<std::size_t>(std::clamp(std::ceil(len / h), 16.0, 4096.0));
  };
  const std::size_t nx = cells(spec.width), ny = cells(spec.height);
  const double hx = spec.width / static_cast<double>(nx), hy = spec.height / static_cast<double>(ny);
  double sum = 0.0;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const double s = grading_scale(g, (static_cast<double>(i) + 0.5) * hx,
                                     (static_cast<double>(j) + 0.5) * hy);
      sum += 1.0 / (s * s);
    }
  }
  return sum * hx * hy;
}

void set_radii(World& w, const std::vector<double>& base, double scale) {
  for (std::size_t i = 0; i < base.size(); ++i) w.particles.radius[i] = base[i] * scale;
  w.update_masses();
}

}  // namespace

std::size_t expected_particle_count(const SpecimenSpec& spec) {
  double rmin = spec.radius_min, rmax = spec.radius_min * spec.radius_ratio;
  // A graded box holds as many disks as a uniform fine one of its
  // equivalent area (the integral of the local disk density).
  const double area = spec.grading.graded() ? graded_equivalent_area(spec) : spec.width * spec.height;
  double n = (1.0 - spec.porosity) * area / (kPi * mean_square_radius(rmin, rmax));
  return static_cast<std::size_t>(std::llround(n));
}

std::uint64_t run_to_equilibrium(World& w, double ratio, double stress_tol,
                                 std::uint64_t max_steps, std::uint64_t every,
                                 const std::function<bool(std::uint64_t)>& keep_going) {
  std::uint64_t done = 0;
  while (done < max_steps && w.health.ok()) {
    done += w.run(std::min(every, max_steps - done));
    if (keep_going && !keep_going(done)) break;
    bool walls_ok = true;
    for (std::size_t k = 0; k < 4; ++k) {
      if (!w.walls.active[k] || w.walls.mode[k] != WallMode::servo) continue;
      double target = w.walls.target[k];
      double err = std::fabs(w.walls.stress(k, w.settings.thickness) - target);
      if (err > stress_tol * std::max(target, 1.0)) walls_ok = false;
    }
    if (walls_ok && w.unbalanced_force_ratio() < ratio) break;
  }
  return done;
}

Specimen make_specimen(const Material& material, const SpecimenSpec& spec,
                       const GenesisOptions& options) {
  // Genesis runs in a reference material (frictionless, fixed stiffness
  // scale), so the packing is the same for every material. Forces scale with
  // E_c, so the packing is in equilibrium under strain*E_c for any E_c.
  Material frictionless;
  frictionless.density = 2650.0;
  frictionless.contact_modulus = frictionless.bond_modulus = 1.0e9;
  frictionless.stiffness_ratio = frictionless.bond_stiffness_ratio = 2.0;
  frictionless.friction = 0.0;
  const double consolidation_stress = spec.consolidation_strain * frictionless.contact_modulus;
  WorldSettings ws;
  ws.damping = 0.7;
  ws.threads = options.threads;
  ws.grain = options.grain;
  ws.track_energy = false;
  ws.overlap_limit = 0.95;
  World w(frictionless, ws);

  const double rmin = spec.radius_min, rmax = spec.radius_min * spec.radius_ratio;
  const std::size_t n = expected_particle_count(spec);
  CounterRng radius_rng(spec.seed, kRadius), place_rng(spec.seed, kPlacement);
  std::vector<double> base(n);
  for (std::size_t i = 0; i < n; ++i) base[i] = rmin + (rmax - rmin) * radius_rng.uniform(i);

  // Placement at half radius: area fraction (1-n)/4, far below jamming.
  const double s0 = 0.5;
  const Grading& grading = spec.grading;
  if (grading.graded()) {
    // Each disk's size follows the spot it lands on; expansion scales all
    // radii by one factor, so the grading survives it.
    place_graded(w, base, s0, grading, spec.width, spec.height,
                 CounterRng(spec.seed, kGradedPlacement));
    for (std::size_t i = 0; i < n; ++i) base[i] = w.particles.radius[i] / s0;
  } else {
    std::vector<double> small(n);
    for (std::size_t i = 0; i < n; ++i) small[i] = base[i] * s0;
    place_without_overlap(w, small, spec.width, spec.height, place_rng);
  }
  w.walls.pos = {0.0, spec.width, 0.0, spec.height};
  w.update_masses();
  w.configure_walls();
  w.walls.max_step = 0.02 * rmin;

  std::uint64_t used = 0;
  const std::uint64_t budget = options.max_steps;
  // Expansion in stages, relaxing after each.
  const int stages = 8;
  for (int k = 1; k <= stages; ++k) {
    double s = s0 + (1.0 - s0) * k / stages;
    set_radii(w, base, s);
    used += run_to_equilibrium(w, 1e-2, 1.0, std::min<std::uint64_t>(3000, budget - used), 100);
  }
  used += run_to_equilibrium(w, options.equilibrium_ratio, 1.0, (budget - used) / 4, 100);

  // Consolidate to the isotropic stress with all four walls on servo.
  auto servo_all = [&](double stress) {
    for (std::size_t k = 0; k < 4; ++k) {
      w.walls.mode[k] = WallMode::servo;
      w.walls.target[k] = stress;
    }
  };
  servo_all(consolidation_stress);
  used += run_to_equilibrium(w, options.equilibrium_ratio, options.stress_tolerance,
                             (budget - used) / 3, 100);

  // Floater elimination: with the walls held, a floater (fewer than three
  // contacts) grows towards its third-nearest neighbour, at most 5% a round
  // and never beyond r_max; the servo then brings the stress back to the
  // consolidation stress and what still floats is removed.
  const double skin_ratio = w.settings.skin_ratio;
  w.settings.skin_ratio = 1.0;  // see the whole cage of each floater
  w.invalidate();
  for (std::size_t k = 0; k < 4; ++k) w.walls.mode[k] = WallMode::fixed;
  for (int round = 0; round < 10; ++round) {
    std::vector<int> coord = w.coordination();
    const Particles& p = w.particles;
    std::vector<std::vector<double>> gaps(n);
    for (std::size_t k = 0; k < w.contacts.size(); ++k) {
      std::uint32_t i = w.contacts.a[k], j = w.contacts.b[k];
      if (coord[i] >= 3 && coord[j] >= 3) continue;
      double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      double gap = std::sqrt(dx * dx + dy * dy) - p.radius[i] - p.radius[j];
      if (coord[i] < 3) gaps[i].push_back(gap);
      if (coord[j] < 3) gaps[j].push_back(gap);
    }
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (coord[i] >= 3 || gaps[i].size() < 3) continue;
      std::sort(gaps[i].begin(), gaps[i].end());
      double need = w.particles.radius[i] + std::max(0.0, gaps[i][2]) + 1e-4 * rmin;
      // Never beyond the local r_max (r_max itself on a uniform specimen).
      const double local_max =
          grading.graded() ? rmax * grading_scale(grading, w.particles.x[i], w.particles.y[i]) : rmax;
      double grown = std::min({need, local_max, 1.05 * w.particles.radius[i]});
      if (grown > w.particles.radius[i]) {
        w.particles.radius[i] = grown;
        any = true;
      }
    }
    if (!any) break;
    w.update_masses();
    used += run_to_equilibrium(w, options.equilibrium_ratio, options.stress_tolerance,
                               std::min<std::uint64_t>(3000, budget - used), 100);
  }
  w.settings.skin_ratio = skin_ratio;
  w.invalidate();
  servo_all(consolidation_stress);
  used += run_to_equilibrium(w, options.equilibrium_ratio, options.stress_tolerance,
                             (budget - used) / 2, 100);
  std::vector<int> coord = w.coordination();
  std::vector<std::uint8_t> keep(w.particles.size(), 1);
  std::uint32_t removed = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (coord[i] < 3) {
      keep[i] = 0;
      ++removed;
    }
  }
  if (removed) w.remove_particles(keep);
  used += run_to_equilibrium(w, options.equilibrium_ratio, options.stress_tolerance,
                             std::min<std::uint64_t>(5000, budget - used), 100);

  // Bonds between touching and near-touching pairs, in pair order.
  coord = w.coordination();
  Specimen s;
  s.material = material;
  s.spec = spec;
  const Particles& p = w.particles;
  CounterRng ten_rng(spec.seed, kTensile), shear_rng(spec.seed, kShear);
  const double gap_limit = spec.bond_gap * rmin;
  for (std::size_t k = 0; k < w.contacts.size(); ++k) {
    std::uint32_t i = w.contacts.a[k], j = w.contacts.b[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double gap = std::sqrt(dx * dx + dy * dy) - p.radius[i] - p.radius[j];
    // A graded pair bonds within bond_gap times its local r_min (at the
    // pair's midpoint).
    const double limit =
        grading.graded()
            ? gap_limit * grading_scale(grading, 0.5 * (p.x[i] + p.x[j]), 0.5 * (p.y[i] + p.y[j]))
            : gap_limit;
    if (gap >= limit) continue;
    std::uint64_t id = s.bond_a.size();
    s.bond_a.push_back(i);
    s.bond_b.push_back(j);
    s.bond_tensile.push_back(
        strength_sample(ten_rng, id, material.bond_tensile_mean, material.bond_tensile_std));
    s.bond_shear.push_back(
        strength_sample(shear_rng, id, material.bond_shear_mean, material.bond_shear_std));
  }
  s.x = p.x;
  s.y = p.y;
  s.radius = p.radius;
  s.walls = w.walls.pos;
  double solid = 0.0;
  for (double r : p.radius) solid += kPi * r * r;
  double box = (s.walls[kRight] - s.walls[kLeft]) * (s.walls[kTop] - s.walls[kBottom]);
  s.porosity = 1.0 - solid / box;
  double sum = 0.0;
  for (int c : coord) sum += c;
  s.mean_coordination = p.size() ? sum / static_cast<double>(p.size()) : 0.0;
  s.genesis_steps = used;
  s.floaters_removed = removed;
  // Neighbours at nearby indices: every pair loop of a run reads nearby
  // memory (docs/decisions/0013).
  return spatially_ordered(s);
}

std::size_t cut_borehole(World& w, double cx, double cy, double radius) {
  std::vector<std::uint8_t> keep(w.particles.size(), 1);
  std::size_t removed = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    double dx = w.particles.x[i] - cx, dy = w.particles.y[i] - cy;
    if (dx * dx + dy * dy < radius * radius) {
      keep[i] = 0;
      ++removed;
    }
  }
  if (removed) w.remove_particles(keep);
  return removed;
}

namespace {

// Interleaves the low 16 bits of x and y (x in the even bits).
std::uint32_t morton(std::uint32_t x, std::uint32_t y) {
  auto spread = [](std::uint32_t v) {
    v &= 0xFFFFu;
    v = (v | (v << 8)) & 0x00FF00FFu;
    v = (v | (v << 4)) & 0x0F0F0F0Fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
  };
  return spread(x) | (spread(y) << 1);
}

}  // namespace

Specimen renumbered(const Specimen& specimen, std::span<const std::uint32_t> new_index) {
  Specimen s = specimen;
  for (std::size_t i = 0; i < new_index.size(); ++i) {
    s.x[new_index[i]] = specimen.x[i];
    s.y[new_index[i]] = specimen.y[i];
    s.radius[new_index[i]] = specimen.radius[i];
  }
  // Bonds stay sorted by (a, b) with a < b, each with its strengths.
  const std::size_t m = specimen.bond_a.size();
  std::vector<std::uint64_t> pair(m);
  std::vector<std::uint32_t> bond_order(m);
  for (std::size_t k = 0; k < m; ++k) {
    std::uint32_t a = new_index[specimen.bond_a[k]], b = new_index[specimen.bond_b[k]];
    if (a > b) std::swap(a, b);
    pair[k] = (static_cast<std::uint64_t>(a) << 32) | b;
    bond_order[k] = static_cast<std::uint32_t>(k);
  }
  std::sort(bond_order.begin(), bond_order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return pair[a] < pair[b]; });
  for (std::size_t k = 0; k < m; ++k) {
    std::uint32_t o = bond_order[k];
    s.bond_a[k] = static_cast<std::uint32_t>(pair[o] >> 32);
    s.bond_b[k] = static_cast<std::uint32_t>(pair[o] & 0xFFFFFFFFu);
    s.bond_tensile[k] = specimen.bond_tensile[o];
    s.bond_shear[k] = specimen.bond_shear[o];
  }
  return s;
}

Specimen spatially_ordered(const Specimen& specimen) {
  const std::size_t n = specimen.particle_count();
  if (n == 0) return specimen;
  double rmax = 0.0;
  for (double r : specimen.radius) rmax = std::max(rmax, r);
  const double x0 = specimen.walls[kLeft], y0 = specimen.walls[kBottom];
  const double cell = 2.0 * rmax;
  auto cell_of = [&](double v, double origin) {
    double c = std::floor((v - origin) / cell);
    return static_cast<std::uint32_t>(std::clamp(c, 0.0, 65535.0));
  };
  std::vector<std::uint32_t> order(n);
  std::vector<std::uint32_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    order[i] = static_cast<std::uint32_t>(i);
    key[i] = morton(cell_of(specimen.x[i], x0), cell_of(specimen.y[i], y0));
  }
  // Ties (same cell) keep the old order, so the result is deterministic.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  std::vector<std::uint32_t> new_index(n);
  for (std::size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
  return renumbered(specimen, new_index);
}

Specimen with_material(const Specimen& specimen, const Material& material) {
  Specimen s = specimen;
  const Material& old = specimen.material;
  auto rescale = [](double v, double old_mean, double old_std, double mean, double std) {
    double z = old_std > 0.0 ? (v - old_mean) / old_std : 0.0;
    return std::max(mean + z * std, 0.1 * mean);
  };
  for (std::size_t k = 0; k < s.bond_a.size(); ++k) {
    s.bond_tensile[k] = rescale(s.bond_tensile[k], old.bond_tensile_mean, old.bond_tensile_std,
                                material.bond_tensile_mean, material.bond_tensile_std);
    s.bond_shear[k] = rescale(s.bond_shear[k], old.bond_shear_mean, old.bond_shear_std,
                              material.bond_shear_mean, material.bond_shear_std);
  }
  s.material = material;
  return s;
}

std::unique_ptr<World> make_world(const Specimen& specimen, const WorldSettings& settings) {
  auto w = std::make_unique<World>(specimen.material, settings);
  for (std::size_t i = 0; i < specimen.particle_count(); ++i) {
    w->particles.add(specimen.x[i], specimen.y[i], specimen.radius[i]);
  }
  for (std::size_t k = 0; k < specimen.bond_a.size(); ++k) {
    w->add_bond(specimen.bond_a[k], specimen.bond_b[k], specimen.bond_tensile[k],
                specimen.bond_shear[k]);
  }
  w->walls.pos = specimen.walls;
  w->update_masses();
  w->configure_walls();
  return w;
}

}  // namespace fracmap::engine
