// The gather (slot loads summed per particle in a fixed order) and the
// integration (damped leapfrog, PHYSICS.md 1) with its energy terms.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "engine/parallel.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

// 1, -1 or 0, without a branch: a velocity's sign is unpredictable.
inline double sign_of(double v) {
  return static_cast<double>(v > 0.0) - static_cast<double>(v < 0.0);
}

}  // namespace

// Each particle's slots in the gather's order: its contacts as a, as b,
// then its bonds as a, as b (the order of the sums, so of their bits).
void World::build_gather_list() {
  const std::size_t n = particles.size();
  const Contacts& c = contacts;
  const Bonds& bd = bonds;
  // Two bits of each entry are flags: 2^30 slots of each kind at most (a
  // pair list of ~70 GB).
  if (c.size() >= (std::size_t{1} << 30) || bd.size() >= (std::size_t{1} << 30)) {
    throw std::length_error("fracmap: more than 2^30 contacts or bonds");
  }
  gather_first_.assign(n + 1, 0);
  gather_slot_.clear();
  gather_slot_.reserve(2 * (c.size() + bd.size()));
  auto add = [&](std::uint32_t slot, std::uint32_t flags) {
    gather_slot_.push_back(slot << 2 | flags);
  };
  for (std::size_t i = 0; i < n; ++i) {
    gather_first_[i] = static_cast<std::uint32_t>(gather_slot_.size());
    for (std::uint32_t s = c.first_a[i]; s < c.first_a[i + 1]; ++s) add(s, 0);
    for (std::uint32_t s = c.first_b[i]; s < c.first_b[i + 1]; ++s) add(c.as_b[s], kGatherOnB);
    for (std::uint32_t s = bd.first_a[i]; s < bd.first_a[i + 1]; ++s) add(s, kGatherBond);
    for (std::uint32_t s = bd.first_b[i]; s < bd.first_b[i + 1]; ++s) {
      add(bd.as_b[s], kGatherBond | kGatherOnB);
    }
  }
  gather_first_[n] = static_cast<std::uint32_t>(gather_slot_.size());
}

void World::gather_forces() {
  StageTimer timer(profile, Stage::gather_forces);
  Particles& p = particles;
  const bool has_walls = !walls.particle_fx.empty();
  parallel_for_range(p.size(), settings.threads, [&](std::size_t begin, std::size_t end) {
    const double* __restrict ext_fx = p.ext_fx.data();
    const double* __restrict ext_fy = p.ext_fy.data();
    const double* __restrict wall_fx = walls.particle_fx.data();
    const double* __restrict wall_fy = walls.particle_fy.data();
    const std::uint32_t* __restrict first = gather_first_.data();
    const std::uint32_t* __restrict slot = gather_slot_.data();
    const SlotLoad* __restrict cload = contacts.load.data();
    const SlotLoad* __restrict bload = bonds.load.data();
    double* __restrict out_fx = p.fx.data();
    double* __restrict out_fy = p.fy.data();
    double* __restrict out_m = p.moment.data();
    // One loop over a particle's slots, the side picked by arithmetic, not
    // by a branch: four short loops of varying length cost 2.3 mispredicted
    // branches per particle. On a the force counts negative; fx + (-1 * f)
    // is exactly fx - f.
    const double side_sign[2] = {-1.0, 1.0};
    for (std::size_t i = begin; i < end; ++i) {
      double fx = ext_fx[i], fy = ext_fy[i], m = 0.0;
      if (has_walls) {
        fx += wall_fx[i];
        fy += wall_fy[i];
      }
      for (std::uint32_t s = first[i]; s < first[i + 1]; ++s) {
        const std::uint32_t e = slot[s];
        const SlotLoad& l = ((e & kGatherBond) ? bload : cload)[e >> 2];
        const std::uint32_t on_b = e & kGatherOnB;
        fx += side_sign[on_b] * l.fx;
        fy += side_sign[on_b] * l.fy;
        m += l.m[on_b];
      }
      out_fx[i] = fx;
      out_fy[i] = fy;
      out_m[i] = m;
    }
  }, settings.grain);
}

void World::integrate() {
  StageTimer timer(profile, Stage::integrate);
  Particles& p = particles;
  const double h = dt;
  const double a = settings.damping;
  const double limit2 = 0.25 * skin_ * skin_;
  const bool track = settings.track_energy;
  std::atomic<bool> moved{false};
  std::atomic<bool> bad{false};
  std::size_t n = p.size();
  const bool has_fluid = fluid != nullptr;
  // Advances [begin, end); with track, adds the damping, kinetic and fluid
  // work terms of the range in particle order.
  auto advance = [&](std::size_t begin, std::size_t end, bool with_energy, double& damp,
                     double& kin, double& fw) {
    const double* __restrict mass = p.mass.data();
    const double* __restrict inert = p.inertia.data();
    const double* __restrict pfx = p.fx.data();
    const double* __restrict pfy = p.fy.data();
    const double* __restrict pm = p.moment.data();
    const double* __restrict ext_fx = p.ext_fx.data();
    const double* __restrict ext_fy = p.ext_fy.data();
    const double* __restrict x_ref = p.x_ref.data();
    const double* __restrict y_ref = p.y_ref.data();
    const std::uint8_t* __restrict fixed = p.fixed.data();
    double* __restrict pvx = p.vx.data();
    double* __restrict pvy = p.vy.data();
    double* __restrict pw = p.omega.data();
    double* __restrict px = p.x.data();
    double* __restrict py = p.y.data();
    double* __restrict prot = p.rot.data();
    bool range_moved = false, range_bad = false;
    for (std::size_t i = begin; i < end; ++i) {
      double m = mass[i], inertia = inert[i];
      double vx0 = pvx[i], vy0 = pvy[i], w0 = pw[i];
      double fx = pfx[i], fy = pfy[i], mz = pm[i];
      double dfx = -a * std::fabs(fx) * sign_of(vx0);
      double dfy = -a * std::fabs(fy) * sign_of(vy0);
      double dmz = -a * std::fabs(mz) * sign_of(w0);
      double vx1 = vx0, vy1 = vy0, w1 = w0;
      if (!fixed[i]) {
        vx1 = vx0 + (fx + dfx) / m * h;
        vy1 = vy0 + (fy + dfy) / m * h;
        w1 = w0 + (mz + dmz) / inertia * h;
      }
      pvx[i] = vx1;
      pvy[i] = vy1;
      pw[i] = w1;
      double x1 = px[i] + vx1 * h, y1 = py[i] + vy1 * h;
      px[i] = x1;
      py[i] = y1;
      prot[i] += w1 * h;
      if (!std::isfinite(x1) || !std::isfinite(y1) || !std::isfinite(w1)) range_bad = true;
      double ddx = x1 - x_ref[i], ddy = y1 - y_ref[i];
      if (ddx * ddx + ddy * ddy > limit2) range_moved = true;
      if (with_energy && !fixed[i]) {
        damp += -(dfx * (vx0 + vx1) + dfy * (vy0 + vy1) + dmz * (w0 + w1)) * 0.5 * h;
        kin += 0.5 * (m * (vx0 * vx1 + vy0 * vy1) + inertia * w0 * w1);
        if (has_fluid) fw += (ext_fx[i] * (vx0 + vx1) + ext_fy[i] * (vy0 + vy1)) * 0.5 * h;
      }
    }
    if (range_moved) moved.store(true, std::memory_order_relaxed);
    if (range_bad) bad.store(true, std::memory_order_relaxed);
  };
  if (track) {
    // Block sums, combined in block order: the totals are identical at any
    // thread count.
    std::size_t blocks = (n + kReduceBlock - 1) / kReduceBlock;
    std::vector<double> damp_sum(blocks, 0.0), kin_sum(blocks, 0.0), fluid_sum(blocks, 0.0);
    parallel_for_each(blocks, settings.threads, [&](std::size_t b) {
      double ds = 0.0, ks = 0.0, fs = 0.0;
      advance(b * kReduceBlock, std::min(n, (b + 1) * kReduceBlock), true, ds, ks, fs);
      damp_sum[b] = ds;
      kin_sum[b] = ks;
      fluid_sum[b] = fs;
    }, 1);
    double ds = 0.0, ks = 0.0, fs = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      ds += damp_sum[b];
      ks += kin_sum[b];
      fs += fluid_sum[b];
    }
    energy.damping += ds;
    energy.fluid_work += fs;
    kinetic_now_ = ks;
  } else {
    parallel_for_range(n, settings.threads, [&](std::size_t begin, std::size_t end) {
      double d = 0.0, k = 0.0, f = 0.0;
      advance(begin, end, false, d, k, f);
    }, settings.grain);
  }
  if (bad.load()) {
    health.non_finite += 1;
    health.fail(RunStatus::non_finite, steps, 0.0);
  }
  if (moved.load()) needs_rebuild_ = true;
  move_walls();
}

}  // namespace fracmap::engine
