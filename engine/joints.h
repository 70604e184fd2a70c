#pragma once
// Smooth joints (after Mas Ivars et al. 2011, the PFC smooth-joint contact):
// a line along which a pair that straddles it is loaded in the line's own
// frame, not along its line of centres, so the two sides slide past each
// other without riding over the grains. Decision 0043: an option of a
// pre-fracture (`prefracture.smooth_joint`, with `joint_cohesionless` for
// a joint without bonds), outside PHYSICS.md, which gives the band's
// centre line this contact; the default band is the reference's strip of
// weakened bonds.
//
// A joint pair keeps two springs in the joint frame (n_j its normal from
// the pair's a side to its b side, t_j = (-n_j.y, n_j.x)):
// - the contact part: stiffness K_n, K_s = K_n/kappa of the pair's contact
//   law, compression only, Coulomb friction mu; it acts while the disks
//   overlap (the contact exists), with u_n, the overlap along n_j, as its
//   history (at first touch, the disks' overlap times n . n_j);
// - the bond part, while the pair's bond is intact: the bond's k_n A and
//   k_s A on the joint-frame motion, no moment, broken by the bond's own
//   strengths (alpha-scaled in the band) as a parallel bond is.
// Approximations, named: the pair's contact point stays on its line of
// centres (the moments about the centres follow from it), and a pair that
// stops overlapping drops its contact force at once, as a PFC contact that
// is deleted does. A slip of a grain or more would fold the pores'
// polygons (particle centres); the runs of 0043 slip at most 0.11 mm.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fracmap::engine {

struct Joint {
  double ox = 0.0, oy = 0.0;  // m, a point of the line (the band's centre)
  double tx = 1.0, ty = 0.0;  // -, unit tangent
  double half_length = 0.0;   // m, the pairs it takes have their midpoint within this along it
};

// Per-pair code: -1 none, else 2 * joint index + (1 if b lies on the
// normal's side, (-t_y, t_x), of the line). At most kMaxJoints joints.
inline constexpr std::size_t kMaxJoints = 63;

inline std::int8_t joint_code(const std::vector<Joint>& joints, double xa, double ya, double xb,
                              double yb) {
  for (std::size_t k = 0; k < joints.size() && k < kMaxJoints; ++k) {
    const Joint& J = joints[k];
    const double sa = -(xa - J.ox) * J.ty + (ya - J.oy) * J.tx;
    const double sb = -(xb - J.ox) * J.ty + (yb - J.oy) * J.tx;
    if (!((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0))) continue;
    const double along = (0.5 * (xa + xb) - J.ox) * J.tx + (0.5 * (ya + yb) - J.oy) * J.ty;
    if (std::fabs(along) > J.half_length) continue;
    return static_cast<std::int8_t>(2 * k + (sb > 0.0 ? 1 : 0));
  }
  return -1;
}

// The joint frame of a pair with code >= 0: n_j from a's side to b's.
struct JointFrame {
  double nx, ny, tx, ty;
};

inline JointFrame joint_frame(const std::vector<Joint>& joints, std::int8_t code) {
  const Joint& J = joints[static_cast<std::size_t>(code >> 1)];
  const double s = (code & 1) ? 1.0 : -1.0;
  const double nx = -s * J.ty, ny = s * J.tx;
  return {nx, ny, -ny, nx};
}

}  // namespace fracmap::engine
