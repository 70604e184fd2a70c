#include "engine/seismic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fracmap::engine {

namespace {

bool contains(const std::vector<std::uint32_t>& sorted, std::uint32_t v) {
  return std::binary_search(sorted.begin(), sorted.end(), v);
}

// Contact point of the pair (p, q): the middle of the gap (or overlap) on
// the line of centres, as for cracks.
void contact_point(const Particles& pt, std::uint32_t p, std::uint32_t q, double& x, double& y) {
  double dx = pt.x[q] - pt.x[p], dy = pt.y[q] - pt.y[p];
  double d = std::sqrt(dx * dx + dy * dy);
  double gap = d - pt.radius[p] - pt.radius[q];
  double frac = d > 0.0 ? (pt.radius[p] + 0.5 * gap) / d : 0.5;
  x = pt.x[p] + frac * dx;
  y = pt.y[p] + frac * dy;
}

// Calls f(other, fx, fy) for every contact and bond slot of particle p,
// with (fx, fy) the force that p exerts on `other` (slots store the force
// on their b). Broken bonds report zero force, which is their change.
template <class F>
void for_each_pair_force(const World& w, std::uint32_t p, const F& f) {
  const Contacts& c = w.contacts;
  const Bonds& bd = w.bonds;
  if (c.first_a.size() == w.particles.size() + 1) {
    for (std::uint32_t k = c.first_a[p]; k < c.first_a[p + 1]; ++k) {
      f(c.b[k], c.load[k].fx, c.load[k].fy);
    }
    for (std::uint32_t s = c.first_b[p]; s < c.first_b[p + 1]; ++s) {
      std::uint32_t k = c.as_b[s];
      f(c.a[k], -c.load[k].fx, -c.load[k].fy);
    }
  }
  if (bd.first_a.size() == w.particles.size() + 1) {
    for (std::uint32_t k = bd.first_a[p]; k < bd.first_a[p + 1]; ++k) {
      f(bd.b[k], bd.load[k].fx, bd.load[k].fy);
    }
    for (std::uint32_t s = bd.first_b[p]; s < bd.first_b[p + 1]; ++s) {
      std::uint32_t k = bd.as_b[s];
      f(bd.a[k], -bd.load[k].fx, -bd.load[k].fy);
    }
  }
}

}  // namespace

std::string_view to_string(SourceType t) {
  switch (t) {
    case SourceType::shear: return "shear";
    case SourceType::explosive: return "explosive";
    case SourceType::implosive: return "implosive";
  }
  return "unknown";
}

double scalar_moment(double m11, double m12, double m22) {
  // Eigenvalues iso +- dev, so (l1^2 + l2^2)/2 = iso^2 + dev^2.
  double iso = 0.5 * (m11 + m22);
  double half = 0.5 * (m11 - m22);
  return std::sqrt(iso * iso + half * half + m12 * m12);
}

double moment_magnitude(double m0) {
  if (!(m0 > 0.0)) return -std::numeric_limits<double>::infinity();
  return (2.0 / 3.0) * std::log10(m0) - 6.0;
}

double isotropic_ratio(double m11, double m12, double m22) {
  // Feignier & Young (1992): R = tr(M)/(|tr(M)| + sum |deviatoric
  // eigenvalues|); in 2D the deviatoric eigenvalues are +-dev.
  double iso = 0.5 * (m11 + m22);
  double half = 0.5 * (m11 - m22);
  double dev = std::sqrt(half * half + m12 * m12);
  double den = std::fabs(iso) + dev;
  return den > 0.0 ? iso / den : 0.0;
}

SourceType source_type(double m11, double m12, double m22, double threshold) {
  double r = isotropic_ratio(m11, m12, m22);
  if (r > threshold) return SourceType::explosive;
  if (r < -threshold) return SourceType::implosive;
  return SourceType::shear;
}

double estimate_shear_wave_speed(const World& w) { return estimate_wave_speeds(w).s; }

WaveSpeeds estimate_wave_speeds(const World& w) {
  const Material& m = w.material;
  const Particles& p = w.particles;
  double lam = m.bond_radius_ratio;
  double e = 0.5 * (m.contact_modulus + lam * m.bond_modulus);
  double kn = m.contact_modulus + lam * m.bond_modulus;
  double ks = m.contact_modulus / m.stiffness_ratio + lam * m.bond_modulus / m.bond_stiffness_ratio;
  double nu = (kn - ks) / (3.0 * kn + ks);
  double g = e / (2.0 * (1.0 + nu));
  double mass = 0.0;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    x0 = std::min(x0, p.x[i] - p.radius[i]);
    x1 = std::max(x1, p.x[i] + p.radius[i]);
    y0 = std::min(y0, p.y[i] - p.radius[i]);
    y1 = std::max(y1, p.y[i] + p.radius[i]);
  }
  double area = p.size() ? (x1 - x0) * (y1 - y0) : 0.0;
  // Without particles: grain density with the reference porosity 0.16.
  double rho = area > 0.0 && mass > 0.0 ? mass / (area * w.settings.thickness) : 0.84 * m.density;
  WaveSpeeds out;
  out.density = rho;
  out.s = std::sqrt(g / rho);
  out.p = std::sqrt(e / (1.0 - nu * nu) / rho);
  return out;
}

SeismicTracker::SeismicTracker(const SeismicSettings& settings) : settings_(settings) {}

void SeismicTracker::begin(const World& w) {
  seen_ = w.cracks.size();
  next_id_ = 0;
  active_.clear();
  closed_.clear();
  double sum = 0.0;
  for (double r : w.particles.radius) sum += r;
  double diameter = w.particles.size() ? 2.0 * sum / static_cast<double>(w.particles.size()) : 0.0;
  cluster_radius_ = settings_.cluster_diameters * diameter;
  shear_wave_speed_ =
      settings_.shear_wave_speed > 0.0 ? settings_.shear_wave_speed : estimate_shear_wave_speed(w);
}

void SeismicTracker::add_source(Active& e, const World& w, std::uint32_t p) {
  auto it = std::lower_bound(e.sources.begin(), e.sources.end(), p);
  if (it != e.sources.end() && *it == p) return;
  e.sources.insert(it, p);
  // Starting forces of its pairs with particles outside the source; pairs
  // that are not in the contact list now carry no force, so they need none.
  for_each_pair_force(w, p, [&](std::uint32_t q, double fx, double fy) {
    if (contains(e.sources, q)) return;
    e.start_source.push_back(p);
    e.start_other.push_back(q);
    e.start_fx.push_back(fx);
    e.start_fy.push_back(fy);
  });
}

void SeismicTracker::update_extent(Active& e, const World& w) const {
  const Particles& p = w.particles;
  double reach = 0.0;
  for (std::uint32_t i : e.sources) {
    double dx = p.x[i] - e.ev.x, dy = p.y[i] - e.ev.y;
    reach = std::max(reach, std::sqrt(dx * dx + dy * dy) + p.radius[i]);
  }
  e.ev.extent = 2.0 * reach;
}

void SeismicTracker::join(Active& e, const World& w, const Crack& c) {
  e.crack_x.push_back(c.x);
  e.crack_y.push_back(c.y);
  (c.type == CrackType::tensile ? e.ev.cracks_tensile : e.ev.cracks_shear) += 1;
  e.sum_x += c.x;
  e.sum_y += c.y;
  double n = static_cast<double>(e.crack_x.size());
  e.ev.x = e.sum_x / n;
  e.ev.y = e.sum_y / n;
  add_source(e, w, c.a);
  add_source(e, w, c.b);
  update_extent(e, w);
  // Active for the time a shear wave needs to cross the current extent,
  // counted from this crack.
  e.end_time = std::max(e.end_time, c.time + e.ev.extent / shear_wave_speed_);
}

void SeismicTracker::evaluate(Active& e, const World& w) const {
  const Particles& pt = w.particles;
  const double cx = e.ev.x, cy = e.ev.y;
  double mxx = 0.0, mxy = 0.0, myx = 0.0, myy = 0.0;
  // Forces the source exerts on its surroundings now; pairs inside the
  // source cancel (action and reaction at one point) and are skipped.
  for (std::uint32_t p : e.sources) {
    for_each_pair_force(w, p, [&](std::uint32_t q, double fx, double fy) {
      if (contains(e.sources, q) || (fx == 0.0 && fy == 0.0)) return;
      double qx = 0.0, qy = 0.0;
      contact_point(pt, p, q, qx, qy);
      double rx = qx - cx, ry = qy - cy;
      mxx += fx * rx;
      mxy += fx * ry;
      myx += fy * rx;
      myy += fy * ry;
    });
  }
  // Minus the same forces when their source particle joined.
  for (std::size_t k = 0; k < e.start_source.size(); ++k) {
    std::uint32_t p = e.start_source[k], q = e.start_other[k];
    double fx = e.start_fx[k], fy = e.start_fy[k];
    if ((fx == 0.0 && fy == 0.0) || contains(e.sources, q)) continue;
    double qx = 0.0, qy = 0.0;
    contact_point(pt, p, q, qx, qy);
    double rx = qx - cx, ry = qy - cy;
    mxx -= fx * rx;
    mxy -= fx * ry;
    myx -= fy * rx;
    myy -= fy * ry;
  }
  double m12 = 0.5 * (mxy + myx);
  double m0 = scalar_moment(mxx, m12, myy);
  if (m0 > e.ev.m0) {
    e.ev.m11 = mxx;
    e.ev.m12 = m12;
    e.ev.m22 = myy;
    e.ev.m0 = m0;
    e.ev.peak_time = w.time;
  }
}

void SeismicTracker::close(Active& e) {
  e.ev.duration = e.end_time - e.ev.time;
  e.ev.source_particles = static_cast<std::uint32_t>(e.sources.size());
  e.ev.mw = moment_magnitude(e.ev.m0);
  e.ev.type = source_type(e.ev.m11, e.ev.m12, e.ev.m22, settings_.type_threshold);
  closed_.emplace_back(e.id, e.ev);
}

void SeismicTracker::observe(const World& w) {
  const double r2 = cluster_radius_ * cluster_radius_;
  for (; seen_ < w.cracks.size(); ++seen_) {
    const Crack& c = w.cracks[seen_];
    Active* target = nullptr;
    // The oldest active event with a crack within the cluster radius.
    for (Active& e : active_) {
      for (std::size_t k = 0; k < e.crack_x.size() && !target; ++k) {
        double dx = c.x - e.crack_x[k], dy = c.y - e.crack_y[k];
        if (dx * dx + dy * dy <= r2) target = &e;
      }
      if (target) break;
    }
    if (!target) {
      active_.emplace_back();
      target = &active_.back();
      target->id = next_id_++;
      target->ev.time = c.time;
      target->end_time = c.time;
    }
    join(*target, w, c);
  }
  if (active_.empty()) return;
  for (Active& e : active_) evaluate(e, w);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < active_.size(); ++k) {
    if (w.time >= active_[k].end_time) {
      close(active_[k]);
    } else {
      if (kept != k) active_[kept] = std::move(active_[k]);
      ++kept;
    }
  }
  active_.resize(kept);
}

std::vector<SeismicEvent> SeismicTracker::finish() {
  for (Active& e : active_) close(e);
  active_.clear();
  std::sort(closed_.begin(), closed_.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  std::vector<SeismicEvent> out;
  out.reserve(closed_.size());
  for (const auto& [id, ev] : closed_) out.push_back(ev);
  closed_.clear();
  return out;
}

}  // namespace fracmap::engine
