// Contacts: the pair list's update at each rebuild (shear history carried
// over, pair -> bond) and the contact stage, which applies the contact law
// (contacts.h) and, for a bonded pair, the bond law (bond_law.h).
#include "engine/contacts.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

#include "engine/bond_law.h"
#include "engine/neighbors.h"
#include "engine/parallel.h"
#include "engine/relative_motion.h"
#include "engine/world.h"

namespace fracmap::engine {

void World::update_contacts(std::vector<std::uint32_t>& old_a, std::vector<std::uint32_t>& old_b,
                            std::vector<double>& old_fs, std::vector<std::uint8_t>& old_touching,
                            std::vector<std::int8_t>& old_joint, std::vector<double>& old_un) {
  StageTimer timer(profile, Stage::update_contacts);
  std::size_t m = contacts.a.size();
  contacts.fs.assign(m, 0.0);
  contacts.touching.assign(m, 0);
  const bool jointed = !joints_.empty();
  // The joint codes the pairs had (-1: none or new), to see which change.
  std::vector<std::int8_t> carried_joint;
  if (jointed) {
    carried_joint.assign(m, -1);
    contacts.un.assign(m, 0.0);
  } else {
    contacts.joint.clear();
    contacts.un.clear();
  }
  // Both lists are sorted by (a, b): carry shear history by a linear merge.
  std::size_t o = 0;
  for (std::size_t k = 0; k < m && o < old_a.size(); ++k) {
    while (o < old_a.size() &&
           (old_a[o] < contacts.a[k] || (old_a[o] == contacts.a[k] && old_b[o] < contacts.b[k]))) {
      ++o;
    }
    if (o < old_a.size() && old_a[o] == contacts.a[k] && old_b[o] == contacts.b[k]) {
      contacts.fs[k] = old_fs[o];
      if (o < old_touching.size()) contacts.touching[k] = old_touching[o];
      if (jointed && o < old_joint.size()) {
        carried_joint[k] = old_joint[o];
        contacts.un[k] = old_un[o];
      }
    }
  }
  // Pair -> bond, by the same merge (bonds are sorted by (a, b) too).
  contacts.bond.assign(m, -1);
  std::size_t q = 0;
  for (std::size_t k = 0; k < m && q < bonds.size(); ++k) {
    while (q < bonds.size() &&
           (bonds.a[q] < contacts.a[k] || (bonds.a[q] == contacts.a[k] && bonds.b[q] < contacts.b[k]))) {
      ++q;
    }
    if (q < bonds.size() && bonds.a[q] == contacts.a[k] && bonds.b[q] == contacts.b[k]) {
      contacts.bond[k] = static_cast<std::int32_t>(q);
    }
  }
  // Bonds the pair loop does not see: their pair is beyond the skin.
  std::vector<std::uint8_t> paired(bonds.size(), 0);
  for (std::int32_t b : contacts.bond) {
    if (b >= 0) paired[static_cast<std::size_t>(b)] = 1;
  }
  bonds_outside_pairs_.clear();
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!paired[k]) bonds_outside_pairs_.push_back(static_cast<std::uint32_t>(k));
  }
  contacts.fn.assign(m, 0.0);
  contacts.load.assign(m, SlotLoad{});
  contacts.slip_work.assign(m, 0.0);
  contacts.kn.resize(m);
  const double t = settings.thickness, ec = material.contact_modulus;
  for (std::size_t k = 0; k < m; ++k) {
    contacts.kn[k] = contact_stiffness(particles.radius[contacts.a[k]],
                                       particles.radius[contacts.b[k]], t, ec);
  }
  build_incidence(particles.size(), contacts.a, contacts.b, contacts.first_a, contacts.first_b,
                  contacts.as_b);
  if (jointed) start_joint_pairs(carried_joint);
}

void World::set_joints(std::vector<Joint> joints) {
  if (joints.size() > kMaxJoints) {
    throw std::invalid_argument("at most 63 smooth joints in one world");
  }
  joints_ = std::move(joints);
  needs_rebuild_ = true;
}

namespace {

// A vector in one frame, (normal, shear) along (n, t = (-n_y, n_x)), seen
// in another: forces and relative velocities.
void change_frame(double& fn, double& fs, double nx0, double ny0, double nx1, double ny1) {
  const double fx = fn * nx0 - fs * ny0, fy = fn * ny0 + fs * nx0;
  fn = fx * nx1 + fy * ny1;
  fs = -fx * ny1 + fy * nx1;
}

}  // namespace

// Each pair's joint code from where its disks are now. A pair whose code
// changed (at the first rebuild after set_joints, or when a disk crossed a
// joint's line or left its length) keeps its force vector: the contact's
// and the bond's forces are taken into the new frame (a joint pair's
// contact normal force as its overlap along the joint normal), and the
// bond's moment is dropped on joining a joint, which carries none.
void World::start_joint_pairs(const std::vector<std::int8_t>& old_joint) {
  const Particles& p = particles;
  Contacts& c = contacts;
  const std::size_t m = c.size();
  c.joint.assign(m, -1);
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t i = c.a[k], j = c.b[k];
    const std::int8_t code = joint_code(joints_, p.x[i], p.y[i], p.x[j], p.y[j]);
    c.joint[k] = code;
    const std::int8_t was = old_joint[k];
    if (code == was) continue;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double d = std::sqrt(dx * dx + dy * dy);
    if (!(d > 0.0)) continue;
    double nx0 = dx / d, ny0 = dy / d, nx1 = nx0, ny1 = ny0;
    if (was >= 0) {
      const JointFrame f = joint_frame(joints_, was);
      nx0 = f.nx;
      ny0 = f.ny;
    }
    if (code >= 0) {
      const JointFrame f = joint_frame(joints_, code);
      nx1 = f.nx;
      ny1 = f.ny;
    }
    const double overlap = p.radius[i] + p.radius[j] - d;
    double fn = 0.0, fs = 0.0;
    if (overlap > 0.0) {
      fn = was >= 0 ? c.kn[k] * std::max(0.0, c.un[k]) : contact_normal_force(c.kn[k], overlap);
      fs = c.fs[k];
      change_frame(fn, fs, nx0, ny0, nx1, ny1);
    }
    c.fs[k] = fs;
    c.un[k] = code >= 0 ? std::max(0.0, fn) / c.kn[k] : 0.0;
    const std::int32_t b = c.bond[k];
    if (b >= 0 && bonds.intact[static_cast<std::size_t>(b)]) {
      const auto q = static_cast<std::size_t>(b);
      change_frame(bonds.fn[q], bonds.fs[q], nx0, ny0, nx1, ny1);
      if (code >= 0) bonds.m[q] = 0.0;
    }
  }
}

namespace {

struct JointPairResult {
  bool changed = false;      // a never-bonded pair started or stopped touching
  bool at_strength = false;  // its bond reached its strength
  bool over = false;         // its overlap along the joint normal is past the limit
};

// The contact slots the contact loop writes through its own pointers.
struct PairSlots {
  std::uint8_t* touching;
  double *fn, *fs, *slip_work;
  SlotLoad* load;
};

// One joint pair's step (joints.h): both parts in the joint frame, the
// contact part on u_n, the bond part on the joint-frame motion.
JointPairResult joint_pair_forces(std::size_t k, const Particles& p, Contacts& c,
                                  const PairSlots& slot, const std::uint8_t* intact,
                                  const BondArrays& bd, const std::vector<Joint>& joints,
                                  const Velocities& vel, double inv_kappa, double mu, double h,
                                  double limit) {
  JointPairResult out;
  const std::uint32_t i = c.a[k], j = c.b[k];
  const double ri = p.radius[i], rj = p.radius[j];
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  double d = std::sqrt(dx * dx + dy * dy);
  if (!(d > 0.0)) d = 1e-300;
  const double nx = dx / d, ny = dy / d;
  const double overlap = ri + rj - d;
  const double la = ri - 0.5 * overlap, lb = rj - 0.5 * overlap;
  const JointFrame f = joint_frame(joints, c.joint[k]);
  // The relative motion at the contact point, in the joint's frame.
  const RelativeMotion rm = relative_motion(vel, i, j, nx, ny, la, lb);
  double vn = rm.vn, vt = rm.vt;
  change_frame(vn, vt, nx, ny, f.nx, f.ny);
  // The contact part, while the disks overlap.
  const bool touch = overlap > 0.0;
  ContactResult r{0.0, 0.0, 0.0};
  if (touch) {
    // At first touch, the overlap's part along the joint normal.
    c.un[k] = slot.touching[k] ? c.un[k] - vn * h : overlap * (nx * f.nx + ny * f.ny);
    r = contact_law(ContactLaw{c.kn[k], c.kn[k] * inv_kappa, mu}, c.un[k], vt, slot.fs[k], h);
    out.over = c.un[k] > limit * std::min(ri, rj);
  } else {
    c.un[k] = 0.0;
  }
  const std::int32_t b = c.bond[k];
  out.changed = b < 0 && (slot.touching[k] != 0) != touch;
  slot.touching[k] = touch ? 1 : 0;
  slot.fn[k] = r.fn;
  slot.fs[k] = r.fs;
  slot.slip_work[k] = r.slip_work;
  // Force on b at the contact point; its moments about the centres.
  auto load = [&](double fn, double fs) {
    const double fx = fn * f.nx + fs * f.tx, fy = fn * f.ny + fs * f.ty;
    const double ft = -fx * ny + fy * nx;
    return SlotLoad{fx, fy, {-la * ft, -lb * ft}};
  };
  slot.load[k] = load(r.fn, r.fs);
  if (b >= 0 && intact[static_cast<std::size_t>(b)]) {
    const auto q = static_cast<std::size_t>(b);
    const double fn = bd.fn[q] - bd.stiff_n[q] * vn * h;
    const double fs = bd.fs[q] - bd.stiff_s[q] * vt * h;
    bd.fn[q] = fn;
    bd.fs[q] = fs;
    bd.m[q] = 0.0;
    bd.load[q] = load(fn, fs);
    const bool at = at_bond_strength(bd, q, fn, std::fabs(fs), 0.0);  // no moment
    bd.at_strength[q] = at ? 1 : 0;
    out.at_strength = at;
  }
  return out;
}

}  // namespace

void World::contact_forces() {
  StageTimer timer(profile, Stage::contact_forces);
  const Particles& p = particles;
  Contacts& c = contacts;
  const double inv_kappa = 1.0 / material.stiffness_ratio;
  const double mu = material.friction;
  const double h = dt;
  const double limit = settings.overlap_limit;
  std::atomic<std::uint64_t> over{0};
  std::atomic<bool> over_any{false};
  std::atomic<bool> changed{false};
  std::atomic<bool> at_strength{false};
  // Raw, non-aliasing pointers: a store through std::vector<uint8_t> may
  // alias anything, so without them every touching[] write reloads every
  // array. The arithmetic is unchanged (same bits).
  const BondArrays bond_arrays(bonds);
  const bool jointed = !joints_.empty();
  parallel_for_range(c.size(), settings.threads, [&](std::size_t begin, std::size_t end) {
    const BondArrays bond_out = bond_arrays;
    const double* __restrict rad = p.radius.data();
    const double* __restrict px = p.x.data();
    const double* __restrict py = p.y.data();
    const Velocities vel{p.vx.data(), p.vy.data(), p.omega.data()};
    const std::uint32_t* __restrict ca = c.a.data();
    const std::uint32_t* __restrict cb = c.b.data();
    const std::int32_t* __restrict cbond = c.bond.data();
    const double* __restrict ckn = c.kn.data();
    const std::uint8_t* __restrict intact = bonds.intact.data();
    std::uint8_t* __restrict touching = c.touching.data();
    double* __restrict cfn = c.fn.data();
    double* __restrict cfs = c.fs.data();
    SlotLoad* __restrict cload = c.load.data();
    double* __restrict cslip = c.slip_work.data();
    bool local_changed = false, local_at = false;
    std::uint64_t local_over = 0;
    for (std::size_t k = begin; k < end; ++k) {
      if (jointed && c.joint[k] >= 0) {
        const JointPairResult r =
            joint_pair_forces(k, p, c, PairSlots{touching, cfn, cfs, cslip, cload}, intact,
                              bond_out, joints_, vel, inv_kappa, mu, h, limit);
        local_changed |= r.changed;
        local_at |= r.at_strength;
        local_over += r.over ? 1 : 0;
        continue;
      }
      std::uint32_t i = ca[k], j = cb[k];
      double ri = rad[i], rj = rad[j];
      double dx = px[j] - px[i], dy = py[j] - py[i];
      double d2 = dx * dx + dy * dy;
      double reach = ri + rj;
      const bool unbonded = cbond[k] < 0 || !intact[static_cast<std::size_t>(cbond[k])];
      const bool apart = d2 >= reach * reach;
      // One square root and one normal serve the bond and the contact.
      double d = unbonded && apart ? 0.0 : std::sqrt(d2);
      double nx = 0.0, ny = 0.0;
      if (!unbonded) {
        // The pair's parallel bond, with its pair (same arithmetic as
        // bond_forces for the bonds beyond the skin).
        const double db = d > 0.0 ? d : 1e-300;
        nx = dx / db;
        ny = dy / db;
        local_at |= update_bond(bond_out, static_cast<std::size_t>(cbond[k]), i, j, nx, ny, db,
                                ri, rj, vel, h);
      }
      if (apart) {
        // A pair apart with no shear history already holds zeros.
        if (!touching[k] && cfs[k] == 0.0) continue;
        // A pair that never had a bond leaves the pore graph when it opens;
        // a broken one stays in it (an open pair, fluid_graph.h).
        if (touching[k] && cbond[k] < 0) local_changed = true;
        touching[k] = 0;
        cfn[k] = 0.0;
        cfs[k] = 0.0;
        cload[k] = SlotLoad{};
        cslip[k] = 0.0;
        continue;
      }
      double overlap = reach - d;
      double rmin = std::min(ri, rj);
      if (overlap > limit * rmin || !(d > 0.0)) {
        local_over += 1;
        if (!(d > 0.0)) d = 1e-300;
      }
      if (unbonded) {
        nx = dx / d;
        ny = dy / d;
      }
      double la = ri - 0.5 * overlap, lb = rj - 0.5 * overlap;
      RelativeMotion rm = relative_motion(vel, i, j, nx, ny, la, lb);
      ContactLaw law{ckn[k], ckn[k] * inv_kappa, mu};
      ContactResult r = contact_law(law, overlap, rm.vt, cfs[k], h);
      if (!touching[k] && cbond[k] < 0) local_changed = true;
      touching[k] = 1;
      cfn[k] = r.fn;
      cfs[k] = r.fs;
      cslip[k] = r.slip_work;
      cload[k] = {r.fn * nx - r.fs * ny, r.fn * ny + r.fs * nx, {-la * r.fs, -lb * r.fs}};
    }
    if (local_changed) changed.store(true, std::memory_order_relaxed);
    if (local_at) at_strength.store(true, std::memory_order_relaxed);
    if (local_over) {
      over.fetch_add(local_over, std::memory_order_relaxed);
      over_any.store(true, std::memory_order_relaxed);
    }
  }, settings.grain);
  if (settings.track_energy) {
    energy.friction += deterministic_sum(c.size(), settings.threads,
                                         [&](std::size_t k) { return c.slip_work[k]; });
  }
  bonds_at_strength_ = at_strength.load();
  if (changed.load()) topology_changed_ = true;
  if (over_any.load()) {
    health.excessive_overlap += over.load();
    health.fail(RunStatus::excessive_overlap, steps, limit);
  }
}

std::vector<int> World::coordination() {
  if (needs_rebuild_) refresh_neighbors();
  std::vector<int> n(particles.size(), 0);
  const Particles& p = particles;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    std::uint32_t i = contacts.a[k], j = contacts.b[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double reach = p.radius[i] + p.radius[j];
    if (dx * dx + dy * dy < reach * reach) {
      n[i] += 1;
      n[j] += 1;
    }
  }
  return n;
}

}  // namespace fracmap::engine
