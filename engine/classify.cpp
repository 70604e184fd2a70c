#include "engine/classify.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace fracmap::engine {

namespace {

// Single-linkage components of points closer than `link`: label[i] is the
// smallest index of i's component. A cell grid of size `link` keeps it
// O(n) for spread-out cracks.
std::vector<std::size_t> link_components(const std::vector<double>& x, const std::vector<double>& y,
                                         double link) {
  const std::size_t n = x.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  if (n == 0 || !(link > 0.0)) return parent;
  double x0 = *std::min_element(x.begin(), x.end());
  double y0 = *std::min_element(y.begin(), y.end());
  auto cell_of = [&](double v, double origin) {
    return static_cast<std::int64_t>(std::floor((v - origin) / link));
  };
  std::vector<std::pair<std::pair<std::int64_t, std::int64_t>, std::size_t>> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = {{cell_of(x[i], x0), cell_of(y[i], y0)}, i};
  std::sort(cells.begin(), cells.end());
  const double l2 = link * link;
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t cx = cell_of(x[i], x0), cy = cell_of(y[i], y0);
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        std::pair<std::int64_t, std::int64_t> key{cx + dx, cy + dy};
        auto it = std::lower_bound(cells.begin(), cells.end(), key,
                                   [](const auto& c, const auto& k) { return c.first < k; });
        for (; it != cells.end() && it->first == key; ++it) {
          std::size_t j = it->second;
          if (j <= i) continue;
          double ddx = x[j] - x[i], ddy = y[j] - y[i];
          if (ddx * ddx + ddy * ddy > l2) continue;
          std::size_t ri = find(i), rj = find(j);
          if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
        }
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) parent[i] = find(i);
  return parent;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::string_view to_string(InteractionClass c) {
  switch (c) {
    case InteractionClass::cross: return "cross";
    case InteractionClass::dilate: return "dilate";
    case InteractionClass::arrest: return "arrest";
    case InteractionClass::not_reached: return "not_reached";
  }
  return "unknown";
}

std::string_view to_string(CrossSubtype s) {
  switch (s) {
    case CrossSubtype::none: return "none";
    case CrossSubtype::single: return "single";
    case CrossSubtype::multiple: return "multiple";
    case CrossSubtype::offset: return "offset";
  }
  return "unknown";
}

double normal_stress_on(const PreFracture& pf, double sigma_H, double sigma_h) {
  const double st = std::sin(pf.theta);
  return sigma_h + (sigma_H - sigma_h) * st * st;
}

BandPressure band_pressure(const std::vector<PressureSample>& field, const PreFracture& pf,
                           double borehole_x, double borehole_y, double normal_stress,
                           double d, const ClassifyThresholds& th) {
  BandPressure out;
  const double lh = pf.half_length;
  if (!(lh > 0.0) || field.empty()) return out;
  const double st = std::sin(pf.theta), ct = std::cos(pf.theta);
  const double px = borehole_x + pf.distance, py = borehole_y;
  const double bin_len = std::max(th.bin_diameters * d, 1e-12);
  const std::size_t bins = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(2.0 * lh / bin_len)));
  std::vector<double> pv(bins, 0.0), vol(bins, 0.0), psum(bins, 0.0);
  std::vector<std::size_t> count(bins, 0);
  const double reach_across = 0.5 * pf.thickness + th.band_margin_diameters * d;
  for (const PressureSample& s : field) {
    double al = (s.x - px) * ct + (s.y - py) * st, ac = -(s.x - px) * st + (s.y - py) * ct;
    if (std::fabs(al) > lh || std::fabs(ac) > reach_across) continue;
    double f = (al + lh) / (2.0 * lh) * static_cast<double>(bins);
    std::size_t b = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, f)));
    pv[b] += s.pressure * s.volume;
    vol[b] += s.volume;
    psum[b] += s.pressure;
    count[b] += 1;
    out.fluid_volume += s.volume;
    out.max_pressure = std::max(out.max_pressure, s.pressure);
  }
  std::size_t pressurised = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    if (count[b] == 0) continue;
    double p = vol[b] > 0.0 ? pv[b] / vol[b] : psum[b] / static_cast<double>(count[b]);
    if (p > normal_stress) pressurised += 1;
  }
  out.pressurised_fraction = static_cast<double>(pressurised) / static_cast<double>(bins);
  return out;
}

PrefractureOutcome classify(const ClassifyInput& in, const ClassifyThresholds& th) {
  PrefractureOutcome out;
  PrefractureMetrics& m = out.metrics;
  const PreFracture& pf = in.prefracture;
  m.slip = in.slip;

  // Length unit: the mean particle diameter; without it the mean crack
  // size (a bond diameter, about one grain).
  double d = in.particle_diameter;
  if (!(d > 0.0)) {
    double sum = 0.0;
    for (const Crack& c : in.cracks) sum += c.size;
    d = in.cracks.empty() ? pf.thickness : sum / static_cast<double>(in.cracks.size());
  }
  const double link = th.link_diameters * d;
  const double half_t = 0.5 * pf.thickness;
  const double lh = pf.half_length;

  const double st = std::sin(pf.theta), ct = std::cos(pf.theta);
  const double dsigma = in.sigma_H - in.sigma_h;
  m.normal_stress = normal_stress_on(pf, in.sigma_H, in.sigma_h);
  m.shear_stress = 0.5 * dsigma * std::sin(2.0 * pf.theta);

  // Frame of the pre-fracture; `side` makes across positive on the borehole's side.
  const double px = in.borehole_x + pf.distance, py = in.borehole_y;
  const double bh_across = -(in.borehole_x - px) * st + (in.borehole_y - py) * ct;
  const double side = bh_across < 0.0 ? -1.0 : 1.0;
  auto along_of = [&](double x, double y) { return (x - px) * ct + (y - py) * st; };
  auto across_of = [&](double x, double y) { return -(x - px) * st + (y - py) * ct; };

  // Cracks since injection start, with their frame coordinates.
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < in.cracks.size(); ++k) {
    if (in.cracks[k].time < in.injection_start) {
      m.cracks_before_injection += 1;
    } else {
      idx.push_back(k);
    }
  }
  const std::size_t n = idx.size();
  std::vector<double> cx(n), cy(n), along(n), across(n);
  std::vector<std::uint8_t> band(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Crack& c = in.cracks[idx[i]];
    cx[i] = c.x;
    cy[i] = c.y;
    along[i] = along_of(c.x, c.y);
    across[i] = side * across_of(c.x, c.y);
    // in_band marks any band; this one's are those inside its outline
    // (half a grain of margin: the contact point moves before the break).
    band[i] = c.in_band && std::fabs(across[i]) <= half_t + 0.5 * d && std::fabs(along[i]) <= lh + 0.5 * d;
    if (band[i]) {
      if (c.type == CrackType::tensile) {
        m.band_tensile += 1;
      } else {
        m.band_shear += 1;
        m.band_shear_length += c.size;
      }
    }
  }

  // The hydraulic fracture: paths with a crack at the borehole wall.
  std::vector<std::size_t> label = link_components(cx, cy, link);
  std::vector<std::uint8_t> hydraulic_label(n, 0);
  {
    std::size_t nearest = n;
    double best = kInf;
    for (std::size_t i = 0; i < n; ++i) {
      double r = std::hypot(cx[i] - in.borehole_x, cy[i] - in.borehole_y);
      if (in.borehole_radius > 0.0 && r <= in.borehole_radius + link) hydraulic_label[label[i]] = 1;
      if (r < best) {
        best = r;
        nearest = i;
      }
    }
    if (!(in.borehole_radius > 0.0) && nearest < n) hydraulic_label[label[nearest]] = 1;
  }
  std::size_t arrival = n;
  std::size_t arrival_band = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (!hydraulic_label[label[i]]) continue;
    m.hydraulic_cracks += 1;
    double t = in.cracks[idx[i]].time;
    if (band[i]) {
      if (arrival_band == n || t < in.cracks[idx[arrival_band]].time) arrival_band = i;
    } else if (!in.cracks[idx[i]].in_band && across[i] > half_t && across[i] - half_t <= link &&
               std::fabs(along[i]) <= lh + link) {
      if (arrival == n || t < in.cracks[idx[arrival]].time) arrival = i;
    }
  }
  if (arrival == n) arrival = arrival_band;
  if (arrival < n) {
    m.reached = true;
    m.time_reached = in.cracks[idx[arrival]].time - in.injection_start;
    m.arrival_along = along[arrival];
  }

  // Far side: paths of induced cracks beyond the band's far edge, within
  // its shadow (|along| <= L_h). Past the band's ends there is no far side:
  // a fracture that runs along the band and out of its tip, or round it,
  // has not gone through it; those cracks are counted as tip cracks.
  std::vector<std::size_t> far;
  for (std::size_t i = 0; i < n; ++i) {
    if (in.cracks[idx[i]].in_band || !(across[i] < -half_t)) continue;
    if (std::fabs(along[i]) <= lh) {
      far.push_back(i);
    } else if (hydraulic_label[label[i]]) {
      m.tip_cracks += 1;
    }
  }
  std::vector<double> fx(far.size()), fy(far.size());
  for (std::size_t k = 0; k < far.size(); ++k) {
    fx[k] = cx[far[k]];
    fy[k] = cy[far[k]];
  }
  std::vector<std::size_t> flabel = link_components(fx, fy, link);
  struct Path {
    bool rooted = false;
    std::size_t count = 0;
    double reach = 0.0;
  };
  std::vector<Path> paths(far.size());
  auto beyond = [&](std::size_t i) { return -across[i] - half_t; };
  auto is_root = [&](std::size_t i) { return beyond(i) <= link && std::fabs(along[i]) <= lh; };
  for (std::size_t k = 0; k < far.size(); ++k) {
    Path& p = paths[flabel[k]];
    p.count += 1;
    p.reach = std::max(p.reach, beyond(far[k]));
    if (is_root(far[k])) p.rooted = true;
  }
  const double cross_distance = std::max(th.cross_diameters * d, th.cross_fraction * lh);
  auto crossing = [&](const Path& p) {
    return p.rooted && p.reach >= cross_distance && p.count >= th.cross_min_cracks;
  };
  for (const Path& p : paths) {
    if (!p.rooted) continue;
    m.far_cracks += p.count;
    m.far_reach = std::max(m.far_reach, p.reach);
    if (crossing(p)) m.crossing_cracks += p.count;
  }
  // Strands: roots of crossing paths, split where they lie farther apart
  // along the band than the strand separation.
  std::vector<double> roots;  // along
  std::size_t first_root = n;
  for (std::size_t k = 0; k < far.size(); ++k) {
    std::size_t i = far[k];
    if (!crossing(paths[flabel[k]]) || !is_root(i)) continue;
    roots.push_back(along[i]);
    if (first_root == n || in.cracks[idx[i]].time < in.cracks[idx[first_root]].time) first_root = i;
  }
  std::sort(roots.begin(), roots.end());
  const double separation = th.strand_separation_diameters * d;
  for (std::size_t k = 0; k < roots.size(); ++k) {
    if (k == 0 || roots[k] - roots[k - 1] > separation) m.strands += 1;
  }
  if (first_root < n) {
    m.reinitiation_along = along[first_root];
    if (arrival < n) {
      double dal = along[first_root] - along[arrival];
      // Raw across (not side-flipped): a path parallel to x keeps
      // d(along) + d(across)*cot(theta) = 0.
      double dac = side * (across[first_root] - across[arrival]);
      m.offset = std::fabs(std::fabs(st) >= 0.1 ? dal + dac * ct / st : dal);
    }
  }

  // Pressure along the band: the most pressurised field decides.
  if (lh > 0.0) {
    auto look = [&](const std::vector<PressureSample>& field) {
      return band_pressure(field, pf, in.borehole_x, in.borehole_y, m.normal_stress, d, th);
    };
    const BandPressure end = look(in.pressure);
    m.final_pressurised_fraction = end.pressurised_fraction;
    m.fluid_volume = end.fluid_volume;
    m.max_band_pressure = end.max_pressure;
    // Strictly higher wins: the earliest field on a tie, and no time while 0.
    std::vector<const PressureField*> during;
    for (const PressureField& f : in.fields_during) during.push_back(&f);
    std::stable_sort(during.begin(), during.end(),
                     [](const PressureField* a, const PressureField* b) { return a->time < b->time; });
    for (const PressureField* f : during) {
      const BandPressure b = look(f->samples);
      m.max_band_pressure = std::max(m.max_band_pressure, b.max_pressure);
      if (b.pressurised_fraction > m.pressurised_fraction) {
        m.pressurised_fraction = b.pressurised_fraction;
        m.pressurised_time = f->time;
      }
    }
    if (end.pressurised_fraction > m.pressurised_fraction) {
      m.pressurised_fraction = end.pressurised_fraction;
      m.pressurised_time = in.final_time;
    }
  }

  // Decision.
  if (m.reached && m.strands > 0) {
    out.cls = InteractionClass::cross;
    const double offset_limit = std::max(th.offset_diameters * d, th.offset_fraction * lh);
    if (m.strands > 1) {
      out.subtype = CrossSubtype::multiple;
    } else if (m.offset && *m.offset > offset_limit) {
      out.subtype = CrossSubtype::offset;
    } else {
      out.subtype = CrossSubtype::single;
    }
  } else if (m.pressurised_fraction >= th.dilate_fraction && m.band_tensile >= th.dilate_min_tensile) {
    out.cls = InteractionClass::dilate;
  } else if (m.reached) {
    out.cls = InteractionClass::arrest;
  } else {
    out.cls = InteractionClass::not_reached;
  }
  return out;
}

}  // namespace fracmap::engine
