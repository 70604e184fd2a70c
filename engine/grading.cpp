#include "engine/grading.h"

#include <algorithm>
#include <cmath>

namespace fracmap::engine {

namespace {

double shape_distance(const FineShape& s, double x, double y) {
  const double c = std::cos(s.theta), n = std::sin(s.theta);
  const double rx = x - s.cx, ry = y - s.cy;
  const double u = std::fabs(rx * c + ry * n) - s.half_length;
  const double v = std::fabs(-rx * n + ry * c) - s.half_width;
  return std::hypot(std::max(u, 0.0), std::max(v, 0.0)) - s.margin;
}

}  // namespace

double fine_distance(const Grading& g, double x, double y) {
  double d = 1e300;
  for (const FineShape& s : g.fine) d = std::min(d, shape_distance(s, x, y));
  return std::max(d, 0.0);
}

double grading_scale(const Grading& g, double x, double y) {
  if (!g.graded()) return 1.0;
  const double d = fine_distance(g, x, y);
  if (d <= 0.0) return 1.0;
  if (d >= g.transition) return g.ratio;
  const double t = d / g.transition;
  return 1.0 + (g.ratio - 1.0) * t * t * (3.0 - 2.0 * t);
}

std::string grading_problem(const Scene& scene) {
  const Grading& g = scene.specimen.grading;
  if (!g.graded()) return "";
  if (!g.box_x.empty() || !g.box_y.empty()) {
    if (g.box_x.size() != 2 || g.box_y.size() != 2) {
      return "specimen.grading_box_x and specimen.grading_box_y name the fine rectangle "
             "together, [min, max] each";
    }
    return "";
  }
  if (scene.prefractures.empty()) {
    return "specimen.grading's default fine region follows the pre-fractures: add a "
           "pre-fracture or name the region with specimen.grading_box";
  }
  return "";
}

SpecimenSpec genesis_spec(const Scene& scene) {
  SpecimenSpec spec = scene.specimen;
  Grading& g = spec.grading;
  if (!g.graded()) return spec;
  g.fine.clear();
  const double cx = 0.5 * spec.width, cy = 0.5 * spec.height;
  if (g.box_x.size() == 2 && g.box_y.size() == 2) {
    FineShape s;
    s.cx = cx + 0.5 * (g.box_x[0] + g.box_x[1]);
    s.cy = cy + 0.5 * (g.box_y[0] + g.box_y[1]);
    s.half_length = 0.5 * (g.box_x[1] - g.box_x[0]);
    s.half_width = 0.5 * (g.box_y[1] - g.box_y[0]);
    g.fine.push_back(s);
    return spec;
  }
  double lh = 0.0;
  for (const PreFracture& pf : scene.prefractures) lh = std::max(lh, pf.half_length);
  const double m = g.margin * lh;
  FineShape hole;
  hole.cx = cx;
  hole.cy = cy;
  hole.margin = scene.borehole_radius + m;
  g.fine.push_back(hole);
  for (const PreFracture& pf : scene.prefractures) {
    FineShape band;
    band.cx = cx + pf.distance;
    band.cy = cy;
    band.theta = pf.theta;
    band.half_length = pf.half_length;
    band.half_width = 0.5 * pf.thickness;
    band.margin = m;
    g.fine.push_back(band);
    FineShape path;
    path.cx = cx + 0.5 * pf.distance;
    path.cy = cy;
    path.half_length = 0.5 * pf.distance;
    path.margin = m;
    g.fine.push_back(path);
  }
  return spec;
}

}  // namespace fracmap::engine
