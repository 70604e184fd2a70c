#pragma once
// Graded specimens (docs/decisions/0036): the local least radius r_min(x)
// of a specimen whose disks are fine in a region the scene names and grow
// smoothly towards the boundary. Contact and bond stiffnesses do not depend
// on the grain size (decision 0034), so one micro-parameter set serves all
// sizes.
#include <string>

#include "engine/scene.h"

namespace fracmap::engine {

// Distance from (x, y) to the grading's fine region, m (0 inside; a huge
// number when the region is empty).
double fine_distance(const Grading& g, double x, double y);

// r_min(x, y) / radius_min: 1 in the fine region, R at `transition` from it
// and beyond, a smoothstep of the distance between (continuous, with a
// continuous slope). Exactly 1 for a uniform grading.
double grading_scale(const Grading& g, double x, double y);

// The scene's specimen with its fine region resolved in specimen
// coordinates (the borehole at the box centre): the scene's rectangle when it
// names one, else the borehole, each pre-fracture's band and the path from
// the borehole to each band's centre, all widened by margin * max L_h.
// A uniform specimen comes back unchanged (same bytes, same cache key).
SpecimenSpec genesis_spec(const Scene& scene);

// Why the scene's grading cannot be resolved, or "" when it can.
std::string grading_problem(const Scene& scene);

}  // namespace fracmap::engine
