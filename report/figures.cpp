#include "report/figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "studies/scene_schema.h"

namespace fracmap::report {

namespace {

// Okabe-Ito colours: distinct for colour-blind readers; each map class also
// has its own shape and fill, so greyscale prints stay readable.
constexpr Rgb kBlue{0, 114, 178};
constexpr Rgb kOrange{230, 159, 0};
constexpr Rgb kVermilion{213, 94, 0};
constexpr Rgb kGreen{0, 158, 115};
constexpr Rgb kPurple{204, 121, 167};
constexpr Rgb kGrey{120, 120, 120};
constexpr Rgb kLightGrey{200, 200, 200};
constexpr Rgb kDarkGrey{70, 70, 70};

std::string mpa(double v) { return fmt::format("{:.3g}", v); }

// Map glyph keys (CellStyle::key), in legend and pie order.
constexpr std::array<const char*, 7> kMapKeys{"cross",       "dilate", "arrest", "undecided",
                                              "not_reached", "failed", "pending"};

// --- field figures --------------------------------------------------------

struct Frame {
  double x0, x1, y0, y1;  // m
  bool has_centre = false;
  double cx = 0.0, cy = 0.0;
};

std::optional<Frame> field_frame(const RunDetail& d) {
  const double inf = std::numeric_limits<double>::infinity();
  Frame f{inf, -inf, inf, -inf};
  auto grow = [&](double x, double y, double r) {
    f.x0 = std::min(f.x0, x - r);
    f.x1 = std::max(f.x1, x + r);
    f.y0 = std::min(f.y0, y - r);
    f.y1 = std::max(f.y1, y + r);
  };
  if (d.snapshot) {
    const auto& s = d.snapshot->state;
    for (std::size_t i = 0; i < s.x.size(); ++i) grow(s.x[i], s.y[i], s.radius[i]);
    if (d.snapshot->extras.has_centre) {
      f.has_centre = true;
      f.cx = d.snapshot->extras.centre_x;
      f.cy = d.snapshot->extras.centre_y;
    } else if (!s.x.empty()) {
      f.has_centre = true;
      f.cx = 0.5 * (f.x0 + f.x1);
      f.cy = 0.5 * (f.y0 + f.y1);
    }
  }
  if (!(f.x1 > f.x0)) {
    for (const auto& c : d.cracks) grow(c.x, c.y, c.size);
    for (const auto& e : d.events) grow(e.x_m, e.y_m, 0.0);
    if (!(f.x1 >= f.x0)) return std::nullopt;
    double pad = std::max(0.1 * std::max(f.x1 - f.x0, f.y1 - f.y0), 5e-3);
    f.x0 -= pad;
    f.x1 += pad;
    f.y0 -= pad;
    f.y1 += pad;
  }
  return f;
}

struct Field {
  Drawing d;
  Axes ax;
  double px_per_m;
  double unit = 1e3;  // axis units per metre: mm for a laboratory block, m for a field slice
  double X(double x) const { return ax.x(x * unit); }
  double Y(double y) const { return ax.y(y * unit); }
  double R(double r) const { return r * px_per_m; }
  double legend_x() const { return ax.left + ax.width + 20; }
};

// `size`: the plot's longer side; `legend`: the width kept right of it;
// `below`: the height kept under the x label (a compact panel's key).
Field make_field(const Frame& f, const std::string& title, double size = 440.0, double legend = 220.0,
                 double below = 0.0) {
  double wx = f.x1 - f.x0, wy = f.y1 - f.y0;
  double ppm = std::min(size / wx, size / wy);
  double pw = wx * ppm, ph = wy * ppm;
  const double left = 72, top = 40;
  // Metres once the frame is a metre or more across (ticks of 10^5 mm read badly).
  const double unit = std::max(wx, wy) >= 1.0 ? 1.0 : 1e3;
  Field fld{Drawing(left + pw + legend, top + ph + 58 + below), {}, ppm, unit};
  fld.ax = Axes::make(left, top, pw, ph, f.x0 * unit, f.x1 * unit, f.y0 * unit, f.y1 * unit);
  const char* u = unit == 1.0 ? "m" : "mm";
  draw_axes(fld.d, fld.ax, fmt::format("x ({})", u), fmt::format("y ({})", u), title, false);
  return fld;
}

// Pre-fracture bands (dashed outline) and the borehole.
void draw_context(Field& fld, const RunInfo& run, const Frame& f) {
  if (!f.has_centre) return;
  for (const auto& pf : run.scene.prefractures) {
    double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
    double nx = -uy, ny = ux;
    double px = f.cx + pf.distance, py = f.cy;
    double h = pf.half_length, t = 0.5 * pf.thickness;
    std::vector<std::pair<double, double>> pts;
    const std::pair<double, double> corners[] = {{h, t}, {h, -t}, {-h, -t}, {-h, t}};
    for (auto [a, b] : corners) {
      pts.emplace_back(fld.X(px + a * ux + b * nx), fld.Y(py + a * uy + b * ny));
    }
    fld.d.polyline(pts, true, stroke_style(kDarkGrey, 1.0, {5.0, 3.0}));
  }
  if (run.scene.borehole_radius > 0.0) {
    fld.d.circle(fld.X(f.cx), fld.Y(f.cy), fld.R(run.scene.borehole_radius),
                 fill_style(kWhite, kBlack, 1.5));
  }
}

double legend_row(Field& fld, double y, const std::string& text) {
  fld.d.text(fld.legend_x() + 22, y + 4, text, 12);
  return y + 20;
}

void draw_arrow(Drawing& d, double xa, double ya, double xb, double yb, const Style& s) {
  d.line(xa, ya, xb, yb, s);
  double ang = std::atan2(yb - ya, xb - xa), h = 6.0;
  Style head = fill_style(s.stroke_colour, s.stroke_colour, 1.0);
  d.polyline({{xb, yb},
              {xb - h * std::cos(ang - 0.45), yb - h * std::sin(ang - 0.45)},
              {xb - h * std::cos(ang + 0.45), yb - h * std::sin(ang + 0.45)}},
             true, head);
}

// Principal axes of an event's symmetric 2x2 moment tensor: unit vector
// and eigenvalue of each.
struct PrincipalAxis {
  double ux, uy, value;
};
std::array<PrincipalAxis, 2> principal_axes(const EventRow& e) {
  double mean = 0.5 * (e.m11 + e.m22), diff = 0.5 * (e.m11 - e.m22);
  double rad = std::hypot(diff, e.m12);
  double phi = 0.5 * std::atan2(2.0 * e.m12, e.m11 - e.m22);
  return {PrincipalAxis{std::cos(phi), std::sin(phi), mean + rad},
          PrincipalAxis{-std::sin(phi), std::cos(phi), mean - rad}};
}

// The glyph of one axis at pixel (x, y): a tension axis as outward arrows, a
// compression axis as inward ones, `len` pixels each way.
void draw_principal_axis(Drawing& d, double x, double y, const PrincipalAxis& a, double len,
                         const Style& tension, const Style& compression) {
  double dx = len * a.ux, dy = -len * a.uy;
  if (a.value > 0.0) {
    draw_arrow(d, x, y, x + dx, y + dy, tension);
    draw_arrow(d, x, y, x - dx, y - dy, tension);
  } else {
    draw_arrow(d, x + dx, y + dy, x, y, compression);
    draw_arrow(d, x - dx, y - dy, x, y, compression);
  }
}

}  // namespace

// --- map --------------------------------------------------------------------

CellStyle cell_style(const MapRow& row) {
  if (row.cls == "cross") return {"cross", "cross", Marker::circle, kBlue, true};
  if (row.cls == "dilate") return {"dilate", "dilate", Marker::square, kOrange, false};
  if (row.cls == "arrest") return {"arrest", "arrest", Marker::triangle, kVermilion, true};
  if (row.cls == "not_reached") {
    return {"not_reached", "not reached", Marker::diamond, kGreen, false};
  }
  if (row.cls == "undecided") return {"undecided", "undecided", Marker::triangle_down, kPurple, false};
  if (row.status == "failed") return {"failed", "run failed", Marker::x_mark, kBlack, false};
  return {"pending", "no result yet", Marker::ring_dashed, kGrey, false};
}

std::string subtype_letter(const std::string& subtype) {
  if (subtype == "single") return "s";
  if (subtype == "multiple") return "m";
  if (subtype == "offset") return "o";
  if (subtype == "tip") return "t";
  return subtype.empty() ? "" : subtype.substr(0, 1);
}

std::string axis_label(const std::string& axis, const std::string& value) {
  std::string v = value;
  if (!v.empty() && v.front() == '{') {  // a linked axis: {"sigma_H":13,"sigma_h":3}
    std::string t;
    for (char c : v) {
      if (c == '{' || c == '}' || c == '"') continue;
      t += c == ':' ? std::string("=") : c == ',' ? std::string(", ") : std::string(1, c);
    }
    v = t;
  }
  const study::UnitSpelling* best = nullptr;
  for (const study::UnitSpelling& u : study::unit_spellings()) {
    const std::string suffix = "_" + std::string(u.suffix);
    if (axis.size() > suffix.size() && axis.ends_with(suffix) &&
        (best == nullptr || u.suffix.size() > best->suffix.size())) {
      best = &u;
    }
  }
  if (best == nullptr) return fmt::format("{} = {}", axis, v);
  std::string unit;
  for (char c : best->text) unit += c == '*' ? std::string("·") : std::string(1, c);
  return fmt::format("{} = {} {}", axis.substr(0, axis.size() - best->suffix.size() - 1), v, unit);
}

bool map_coordinate_axis(const std::string& axis) {
  for (const char* k : {"theta", "sigma", "stress", "alpha", "beta", "strength_ratio", "aperture_ratio"}) {
    if (axis.find(k) != std::string::npos) return true;
  }
  return false;
}

namespace {

// The map's own coordinates of a row: what panel_axes compares within.
std::string map_coordinates(const MapRow& r) {
  return fmt::format("{:.9g}|{:.9g}|{:.9g}|{:.9g}|{:.9g}|{}|{}|{}", r.theta_deg, r.sigma_H_MPa,
                     r.sigma_h_MPa, r.alpha, r.beta, r.fidelity, r.seed, r.prefracture);
}

// Numbers by value, anything else as text.
bool value_less(const std::string& a, const std::string& b) {
  char* ea = nullptr;
  char* eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  const bool na = !a.empty() && *ea == '\0', nb = !b.empty() && *eb == '\0';
  if (na && nb && x != y) return x < y;
  if (na != nb) return na;
  return a < b;
}

}  // namespace

std::vector<std::string> panel_axes(const std::vector<MapRow>& rows) {
  std::vector<std::string> names;
  std::map<std::string, std::map<std::string, std::set<std::string>>> values;
  for (const MapRow& r : rows) {
    const std::string at = map_coordinates(r);
    for (const auto& [axis, value] : r.axes) {
      if (axis.find("seed") != std::string::npos) continue;  // seeds make cells, not panels
      if (!values.count(axis)) names.push_back(axis);
      values[axis][at].insert(value);
    }
  }
  std::vector<std::string> out;
  for (const std::string& n : names) {
    const auto& by_at = values[n];
    if (std::any_of(by_at.begin(), by_at.end(), [](const auto& kv) { return kv.second.size() > 1; })) {
      out.push_back(n);
    }
  }
  return out;
}

std::string MapPanel::title() const {
  std::string t = fmt::format("α = {:g}, β = {:g}, fidelity {}", alpha, beta,
                              fidelity.empty() ? "?" : fidelity);
  for (const auto& [axis, value] : axes) t += ", " + axis_label(axis, value);
  return t;
}

std::vector<MapPanel> map_panels(const std::vector<MapRow>& rows) {
  const std::vector<std::string> extra = panel_axes(rows);
  std::map<std::string, MapPanel> by;
  for (const auto& r : rows) {
    std::vector<std::pair<std::string, std::string>> axes;
    for (const std::string& a : extra) {
      auto it = std::find_if(r.axes.begin(), r.axes.end(), [&](const auto& kv) { return kv.first == a; });
      axes.emplace_back(a, it == r.axes.end() ? std::string("?") : it->second);
    }
    std::string key = fmt::format("{:.9g}|{:.9g}|{}", r.alpha, r.beta, r.fidelity);
    for (const auto& kv : axes) key += "|" + kv.second;
    auto& p = by[key];
    p.alpha = r.alpha;
    p.beta = r.beta;
    p.fidelity = r.fidelity;
    p.axes = std::move(axes);
    p.rows.push_back(r);
  }
  std::vector<MapPanel> out;
  for (auto& [k, p] : by) out.push_back(std::move(p));
  std::sort(out.begin(), out.end(), [](const MapPanel& a, const MapPanel& b) {
    if (a.alpha != b.alpha) return a.alpha < b.alpha;
    if (a.beta != b.beta) return a.beta < b.beta;
    if (a.fidelity != b.fidelity) return a.fidelity < b.fidelity;
    for (std::size_t i = 0; i < a.axes.size() && i < b.axes.size(); ++i) {
      if (a.axes[i].second != b.axes[i].second) return value_less(a.axes[i].second, b.axes[i].second);
    }
    return false;
  });
  return out;
}

std::optional<std::string> lab_class(double theta_deg, double sigma_H_MPa, double sigma_h_MPa) {
  auto near = [](double a, double b) { return std::fabs(a - b) < 1e-6; };
  const bool on_theta = near(theta_deg, 30) || near(theta_deg, 60) || near(theta_deg, 90);
  const bool on_pair = (near(sigma_H_MPa, 13) && near(sigma_h_MPa, 3)) ||
                       (near(sigma_H_MPa, 10) && near(sigma_h_MPa, 3)) ||
                       (near(sigma_H_MPa, 10) && near(sigma_h_MPa, 5)) ||
                       (near(sigma_H_MPa, 8) && near(sigma_h_MPa, 5));
  if (!on_theta || !on_pair) return std::nullopt;
  // "High dsigma" read as the two largest of the four: 10 and 7 MPa.
  const bool high = sigma_H_MPa - sigma_h_MPa > 6.0;
  if (high && theta_deg >= 60.0 - 1e-6) return "cross";
  if (high) return "arrest";
  return "dilate";
}

Drawing map_figure(const MapPanel& panel, const CriteriaInputs& in, bool lab) {
  const double left = 72, top = 44, pw = 500, ph = 380;
  Drawing d(left + pw + 260, top + ph + 60);
  double xmin = 0.0, xmax = 90.0, ymax = 0.0;
  std::set<double> sigma_hs;
  for (const auto& r : panel.rows) {
    xmin = std::min(xmin, r.theta_deg);
    xmax = std::max(xmax, r.theta_deg);
    ymax = std::max(ymax, r.dsigma_MPa);
    sigma_hs.insert(r.sigma_h_MPa);
  }
  ymax = std::max(ymax * 1.25, 1.0);
  // Criteria are drawn over the angles they are defined for (0..90 deg).
  const double th_lo = std::max(xmin, 0.0), th_hi = xmax <= 90.0 ? 90.0 : xmax;
  xmin -= 3.0;
  xmax += 4.0;
  double ylo = 0.0;
  nice_range(ylo, ymax, 6);
  Axes ax = Axes::make(left, top, pw, ph, xmin, xmax, 0.0, ymax);
  draw_axes(d, ax, "approach angle θ (deg)", "Δσ = σH − σh (MPa)", panel.title());
  if (lab) {
    // The laboratory's regions over its matrix (theta 30/60/90, dsigma 3/5/7/10),
    // split halfway between the tested values: theta 45, dsigma 6 MPa.
    d.begin_group({"lab-region", {}, "Laboratory outcomes, Zhou et al. 2008 (PHYSICS.md 5)"});
    auto region = [&](double t0, double t1, double s0, double s1, Rgb c, const char* label) {
      t0 = std::max(t0, xmin);
      t1 = std::min(t1, xmax);
      s1 = std::min(s1, ymax);
      if (t1 <= t0 || s1 <= s0) return;
      Style st;
      st.stroke = true;
      st.stroke_colour = c;
      st.stroke_width = 1.0;
      st.dash = {3.0, 3.0};
      st.fill = true;
      st.fill_colour = c;
      st.opacity = 0.10;
      d.rect(ax.x(t0), ax.y(s1), ax.x(t1) - ax.x(t0), ax.y(s0) - ax.y(s1), st);
      d.text(Text{ax.x(t0) + 4, ax.y(s1) + 12, label, 10, Anchor::start, 0.0, false, c});
    };
    region(45.0, 97.5, 6.0, 11.5, kBlue, "lab: cross");
    region(15.0, 45.0, 6.0, 11.5, kVermilion, "lab: arrest");
    region(15.0, 97.5, 2.0, 6.0, kOrange, "lab: dilate");
    d.end_group();
  }

  // Criteria, clipped to the plot.
  auto curve = [&](auto fn, const Style& style) {
    std::vector<std::pair<double, double>> seg;
    std::pair<double, double> first{-1, -1}, last{-1, -1};
    auto flush = [&] {
      if (seg.size() > 1) d.polyline(seg, false, style);
      seg.clear();
    };
    for (int i = 0; i <= 360; ++i) {
      double th = th_lo + (th_hi - th_lo) * i / 360.0;
      std::optional<double> v = fn(th);
      if (!v || *v < 0.0 || *v > ymax) {
        flush();
        continue;
      }
      seg.emplace_back(ax.x(th), ax.y(*v));
      if (first.first < 0) first = seg.back();
      last = seg.back();
    }
    flush();
    return std::pair{first, last};
  };
  const Style blanton = stroke_style(kDarkGrey, 2.0);
  const Style wt_open = stroke_style(kBlue, 2.0, {7.0, 4.0});
  const Style wt_slip = stroke_style(kVermilion, 2.0, {2.0, 3.0});
  const Style rp = stroke_style(kBlack, 3.0);
  d.begin_group({"criterion", {{"criterion", "blanton"}}, "Blanton 1986"});
  auto top_b = curve([&](double th) { return blanton_dsigma(in, th); }, blanton).first;
  if (top_b.first > 0) d.text(top_b.first + 6, top_b.second + 14, "B", 12);
  d.end_group();
  d.begin_group({"criterion", {{"criterion", "wt-opening"}}, "Warpinski-Teufel opening"});
  auto end_o = curve([&](double th) { return wt_opening_dsigma(in, th); }, wt_open).second;
  if (end_o.first > 0) d.text(end_o.first + 4, end_o.second - 6, "WT-o", 12);
  d.end_group();
  d.begin_group({"criterion", {{"criterion", "wt-slip"}}, "Warpinski-Teufel slip"});
  double theta_slip = std::atan(1.0 / in.mu_f) * 180.0 / std::numbers::pi;
  if (wt_slip_everywhere(in, 1.0)) {
    double x = ax.x(theta_slip);
    d.line(x, ax.top, x, ax.top + ax.height, wt_slip);
    d.text(x + 4, ax.top + 14, fmt::format("WT-s: slip for θ < {:.1f}°", theta_slip), 11);
  } else {
    auto end_s = curve([&](double th) { return wt_slip_dsigma(in, th); }, wt_slip).second;
    if (end_s.first > 0) d.text(end_s.first + 4, end_s.second + 14, "WT-s", 12);
  }
  d.end_group();
  d.begin_group({"criterion", {{"criterion", "renshaw-pollard"}}, "Renshaw-Pollard 1995"});
  double last_label_y = -1e9;
  std::string pending_label;
  std::pair<double, double> label_at{0, 0};
  for (double sh : sigma_hs) {
    double v = renshaw_pollard_dsigma(in, sh);
    if (v < 0.0 || v > ymax) continue;
    double x = ax.x(90.0), y = ax.y(v);
    d.line(x - 22, y, x, y, rp);
    if (std::fabs(y - last_label_y) < 13.0 && !pending_label.empty()) {
      pending_label += fmt::format(", {:g}", sh);  // lines too close for two labels
      continue;
    }
    if (!pending_label.empty()) {
      d.text(label_at.first, label_at.second, pending_label, 11, Anchor::end);
    }
    pending_label = fmt::format("RP σh={:g}", sh);
    label_at = {x - 24, y + 4};
    last_label_y = y;
  }
  if (!pending_label.empty()) d.text(label_at.first, label_at.second, pending_label, 11, Anchor::end);
  d.end_group();

  // One glyph per cell and pre-fracture; distinct cells at one (theta,
  // dsigma) are spread sideways.
  std::vector<std::vector<const MapRow*>> glyphs;
  std::map<std::pair<std::int64_t, std::int64_t>, std::size_t> glyph_of;
  for (const auto& r : panel.rows) {
    auto [it, fresh] = glyph_of.emplace(std::pair{r.cell, r.prefracture}, glyphs.size());
    if (fresh) glyphs.emplace_back();
    glyphs[it->second].push_back(&r);
  }
  std::map<std::pair<long, long>, int> at, seen;
  auto key = [](const MapRow& r) {
    return std::pair{std::lround(r.theta_deg * 1e3), std::lround(r.dsigma_MPa * 1e3)};
  };
  for (const auto& g : glyphs) ++at[key(*g.front())];
  bool any_pie = false, any_disagree = false;
  for (const auto& g : glyphs) {
    const MapRow& r = *g.front();
    int n = at[key(r)], k = seen[key(r)]++;
    double x = ax.x(r.theta_deg) + (k - 0.5 * (n - 1)) * 20.0;
    double y = ax.y(r.dsigma_MPa);
    // Runs by class, in legend order.
    std::map<std::string, std::vector<const MapRow*>> by_key;
    for (const MapRow* m : g) by_key[cell_style(*m).key].push_back(m);
    std::string split, majority;
    std::size_t most = 0;
    bool tie = false;
    for (const char* c : kMapKeys) {
      auto it = by_key.find(c);
      if (it == by_key.end()) continue;
      split += fmt::format("{}{}:{}", split.empty() ? "" : ",", c, it->second.size());
      if (it->second.size() > most) {
        most = it->second.size();
        majority = c;
        tie = false;
      } else if (it->second.size() == most) {
        tie = true;
      }
    }
    if (tie) majority = "mixed";
    const std::string cell_text = std::to_string(r.cell), runs_text = std::to_string(g.size());
    if (g.size() == 1) {
      CellStyle cs = cell_style(r);
      std::string title = fmt::format(
          "point {}: θ = {:g}°, σH = {:g} MPa, σh = {:g} MPa, Δσ = {:g} MPa, seed {}: {}{}{}{} [{}]",
          r.point, r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa, r.dsigma_MPa, r.seed, cs.label,
          r.subtype.empty() ? "" : " / ", r.subtype, r.crossed_later ? ", crossed later" : "",
          r.run_id);
      d.begin_group({"map-symbol",
                     {{"run", r.run_id}, {"class", cs.key}, {"point", std::to_string(r.point)},
                      {"status", r.status}, {"cell", cell_text}, {"runs", runs_text}, {"split", split}},
                     title});
      draw_marker(d, cs.marker, x, y, 11.0, cs.colour, cs.filled);
      std::string letter = subtype_letter(r.subtype);
      if (r.crossed_later) letter += "x";
      if (!letter.empty()) {
        d.text(Text{x + 7, y - 6, letter, 11, Anchor::start, 0.0, true, kBlack});
      }
      d.end_group();
    } else {
      any_pie = true;
      std::string title = fmt::format(
          "cell {}: θ = {:g}°, σH = {:g} MPa, σh = {:g} MPa, Δσ = {:g} MPa, {} runs:", r.cell,
          r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa, r.dsigma_MPa, g.size());
      for (const char* c : kMapKeys) {
        auto it = by_key.find(c);
        if (it == by_key.end()) continue;
        std::vector<std::string> seeds;
        for (const MapRow* m : it->second) seeds.push_back(std::to_string(m->seed));
        title += fmt::format(" {} {} (seed{} {})", cell_style(*it->second.front()).label,
                             it->second.size(), seeds.size() > 1 ? "s" : "", fmt::join(seeds, ", "));
      }
      d.begin_group({"map-symbol",
                     {{"cell", cell_text}, {"runs", runs_text}, {"class", majority}, {"split", split},
                      {"point", std::to_string(r.point)}},
                     title});
      // A pie of each class's share of the cell's runs, from twelve o'clock clockwise;
      // one class alone: its marker.
      const double radius = 8.0;
      double from = -0.5 * std::numbers::pi;
      for (const char* c : kMapKeys) {
        auto it = by_key.find(c);
        if (it == by_key.end()) continue;
        const CellStyle cs = cell_style(*it->second.front());
        const double to = from + 2.0 * std::numbers::pi * static_cast<double>(it->second.size()) /
                                     static_cast<double>(g.size());
        Style fill;
        fill.stroke = true;
        fill.stroke_colour = kWhite;
        fill.stroke_width = 0.8;
        fill.fill = true;
        fill.fill_colour = cs.key == "pending" ? kLightGrey : cs.colour;
        if (it->second.size() == g.size()) {
          // Every run agrees: the class's own marker, so shapes still tell classes apart.
          draw_marker(d, cs.marker, x, y, 11.0, cs.colour, cs.filled);
        } else {
          std::vector<std::pair<double, double>> pts{{x, y}};
          const int steps = std::max(2, static_cast<int>(std::ceil((to - from) / 0.15)));
          for (int i = 0; i <= steps; ++i) {
            const double a = from + (to - from) * i / steps;
            pts.emplace_back(x + radius * std::cos(a), y + radius * std::sin(a));
          }
          d.polyline(std::move(pts), true, fill);
        }
        from = to;
      }
      if (by_key.size() > 1) d.circle(x, y, radius, stroke_style(kBlack, 1.0));
      d.text(Text{x + radius + 2, y - 5, runs_text, 10, Anchor::start, 0.0, true, kBlack});
      d.end_group();
    }
    if (lab) {
      const std::optional<std::string> ref = lab_class(r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa);
      const bool classified = majority == "cross" || majority == "dilate" || majority == "arrest" ||
                              majority == "undecided" || majority == "not_reached" || majority == "mixed";
      if (ref && classified && majority != *ref) {
        any_disagree = true;
        d.begin_group({"lab-disagree", {{"cell", cell_text}, {"lab", *ref}, {"model", majority}},
                       fmt::format("the laboratory {} here; the model: {}", *ref == "cross" ? "crossed"
                                   : *ref == "arrest" ? "arrested" : "dilated", majority)});
        d.text(Text{x, y + 20, "≠", 13, Anchor::middle, 0.0, true, kVermilion});
        d.end_group();
      }
    }
  }

  // Legend.
  double lx = left + pw + 24, ly = top + 6;
  d.text(Text{lx, ly, "outcome", 13, Anchor::start, 0.0, true, kBlack});
  ly += 20;
  for (const char* k : kMapKeys) {
    MapRow probe;
    probe.cls = k;
    if (std::string(k) == "failed" || std::string(k) == "pending") {
      probe.cls.clear();
      probe.status = k;
    }
    CellStyle cs = cell_style(probe);
    draw_marker(d, cs.marker, lx + 8, ly - 4, 11.0, cs.colour, cs.filled);
    d.text(lx + 22, ly, cs.label, 12);
    ly += 20;
  }
  d.text(lx, ly, "letter: crossing subtype", 11);
  ly += 15;
  d.text(lx, ly, "s single, m multiple, o offset, t tip", 11);
  ly += 15;
  d.text(lx, ly, "x: dilated or arrested, crossed later", 11);
  ly += 15;
  if (any_pie) {
    d.text(lx, ly, "pie: a cell's runs (seeds) by class,", 11);
    ly += 15;
    d.text(lx, ly, "number: its runs (one: no number)", 11);
    ly += 15;
  }
  if (lab) {
    d.text(lx, ly, "shaded: laboratory outcome regions", 11);
    ly += 15;
    d.text(lx, ly, "(Zhou et al. 2008, PHYSICS.md 5)", 11);
    ly += 15;
    if (any_disagree) {
      d.text(Text{lx, ly, "≠", 12, Anchor::start, 0.0, true, kVermilion});
      d.text(lx + 12, ly, "model differs from the laboratory", 11);
      ly += 15;
    }
  }
  ly += 11;
  d.text(Text{lx, ly, "criteria (crossing above)", 13, Anchor::start, 0.0, true, kBlack});
  ly += 20;
  auto legend_line = [&](const Style& s, const std::string& label) {
    d.line(lx, ly - 4, lx + 18, ly - 4, s);
    d.text(lx + 24, ly, label, 12);
    ly += 18;
  };
  legend_line(blanton, fmt::format("B: Blanton, b = {:.2f}", in.blanton_b));
  legend_line(rp, "RP: Renshaw-Pollard (90°)");
  legend_line(wt_open, "WT-o: opens below");
  legend_line(wt_slip, "WT-s: slips above");
  ly += 8;
  d.text(lx, ly, fmt::format("T0 = {} MPa, μf = {:.2f}", mpa(in.T0), in.mu_f), 11);
  ly += 15;
  d.text(lx, ly, fmt::format("c = {} MPa, p_net = {} MPa", mpa(in.cohesion), mpa(in.net_pressure)),
         11);
  return d;
}

// --- field figures (issue 21; the reference's Fig. 12-14) --------------------

namespace {

// Event colours by source type; shapes differ too, for greyscale prints.
Rgb type_colour(const std::string& type) {
  if (type == "shear") return kVermilion;
  if (type == "explosive") return kBlue;
  return kGreen;  // implosive
}
Marker type_marker(const std::string& type) {
  if (type == "shear") return Marker::square;
  if (type == "explosive") return Marker::circle;
  return Marker::triangle_down;
}
constexpr std::array<const char*, 3> kEventTypes{"shear", "explosive", "implosive"};

bool in_frame(const Frame& f, double x, double y, double r = 0.0) {
  return x - r >= f.x0 && x + r <= f.x1 && y - r >= f.y0 && y + r <= f.y1;
}


// Crack lines (faint: the background the events are read against) inside the frame.
void draw_cracks(Field& fld, const RunDetail& d, const Frame& f, bool faint) {
  const Style tensile = faint ? stroke_style(Rgb{150, 190, 225}, 1.0) : stroke_style(Rgb{40, 90, 150}, 1.6);
  const Style shear = faint ? stroke_style(Rgb{240, 175, 140}, 1.0) : stroke_style(Rgb{170, 60, 0}, 1.6);
  for (const auto& c : d.cracks) {
    if (!in_frame(f, c.x, c.y)) continue;
    double half = std::max(0.5 * fld.R(c.size), 1.5);
    double x = fld.X(c.x), y = fld.Y(c.y);
    double dx = half * std::cos(c.angle), dy = -half * std::sin(c.angle);
    fld.d.line(x - dx, y - dy, x + dx, y + dy, c.type == engine::CrackType::shear ? shear : tensile);
  }
}

// The field figures' frame: the injection's cracks, the events and the
// fault's band, padded by a fifth of their span (a 500 m slice is mostly far
// field); the centre from the stored state, as field_frame.
std::optional<Frame> activity_frame(const RunInfo& run, const RunDetail& d, double injection_start_s) {
  auto whole = field_frame(d);
  if (!whole) return std::nullopt;
  const double inf = std::numeric_limits<double>::infinity();
  Frame f{inf, -inf, inf, -inf, whole->has_centre, whole->cx, whole->cy};
  auto grow = [&](double x, double y) {
    f.x0 = std::min(f.x0, x);
    f.x1 = std::max(f.x1, x);
    f.y0 = std::min(f.y0, y);
    f.y1 = std::max(f.y1, y);
  };
  for (const auto& c : d.cracks) {
    if (c.time >= injection_start_s) grow(c.x, c.y);
  }
  for (const auto& e : d.events) grow(e.x_m, e.y_m);
  if (f.has_centre) {
    grow(f.cx, f.cy);
    for (const auto& pf : run.scene.prefractures) {
      const double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
      grow(f.cx + pf.distance + pf.half_length * ux, f.cy + pf.half_length * uy);
      grow(f.cx + pf.distance - pf.half_length * ux, f.cy - pf.half_length * uy);
    }
  }
  if (!(f.x1 > f.x0) || !(f.y1 > f.y0)) return whole;
  const double pad = 0.2 * std::max(f.x1 - f.x0, f.y1 - f.y0);
  f.x0 = std::max(whole->x0, f.x0 - pad);
  f.x1 = std::min(whole->x1, f.x1 + pad);
  f.y0 = std::max(whole->y0, f.y0 - pad);
  f.y1 = std::min(whole->y1, f.y1 + pad);
  return f;
}

double type_legend(Field& fld, double ly, const RunDetail& d) {
  for (const char* t : kEventTypes) {
    const auto n = std::count_if(d.events.begin(), d.events.end(), [&](const EventRow& e) { return e.type == t; });
    draw_marker(fld.d, type_marker(t), fld.legend_x() + 8, ly, 9.0, type_colour(t), true);
    ly = legend_row(fld, ly - 4, fmt::format("{} ({})", t, n)) + 4;
  }
  return ly;
}

}  // namespace

// --- per run (side by side on the run's page) ---------------------------------

namespace {

// A compact panel of a run's block: the plot's longer side 340 px, no legend
// column, two rows of key under the x label, so three fit across a page.
constexpr double kPanel = 340.0, kPanelRight = 18.0, kPanelKey = 44.0;

Field make_panel(const Frame& f, const std::string& title) {
  return make_field(f, title, kPanel, kPanelRight, kPanelKey);
}

// Key entries under a compact panel: row 0 or 1, from the left edge of the plot.
struct PanelKey {
  Field& fld;
  double x = 0.0;
  int row = -1;
  double y() const { return fld.d.height() - kPanelKey + 4 + 20.0 * row; }
  // Starts row `r`; returns the baseline y of its entries.
  double start(int r) {
    row = r;
    x = fld.ax.left - 40;
    return y();
  }
  // The text of an entry whose symbol (drawn by the caller at x0..x0+18) is before it.
  void entry(const std::string& text, double width) {
    fld.d.text(x + 22, y() + 4, text, 12);
    x += width;
  }
};

Style crack_style(engine::CrackType t) {
  return t == engine::CrackType::shear ? stroke_style(kVermilion, 1.6) : stroke_style(Rgb{0, 60, 130}, 1.6);
}

void draw_crack(Field& fld, const engine::Crack& c, const Style& s, bool box) {
  double half = std::max(0.5 * fld.R(c.size), 2.0);
  double x = fld.X(c.x), y = fld.Y(c.y);
  double dx = half * std::cos(c.angle), dy = -half * std::sin(c.angle);
  fld.d.line(x - dx, y - dy, x + dx, y + dy, s);
  if (box) fld.d.rect(x - 2, y - 2, 4, 4, fill_style(s.stroke_colour, s.stroke_colour, 0.5));
}

// Mean particle radius of a state (0 when empty).
double mean_radius(const db::StateSnapshot& s) {
  double sum = 0.0;
  for (double r : s.state.radius) sum += r;
  return s.state.radius.empty() ? 0.0 : sum / static_cast<double>(s.state.radius.size());
}

}  // namespace

std::string time_text(double t_s) {
  if (!std::isfinite(t_s)) return "—";
  if (std::fabs(t_s) < 1000.0) return fmt::format("{:.3g} s", t_s);
  std::string out = fmt::format("{:.0f} s", t_s);
  if (std::fabs(t_s) >= 3600.0) out += fmt::format(" ({:.3g} h)", t_s / 3600.0);
  return out;
}

double pressure_scale(const std::vector<db::StateSnapshot>& states) {
  double pmax = 0.0;
  for (const auto& s : states) {
    for (double p : s.state.pressure) {
      if (std::isfinite(p)) pmax = std::max(pmax, p);
    }
  }
  return pmax;
}

std::optional<Drawing> snapshot_figure(const RunInfo& run, const RunDetail& d, const db::StateSnapshot& snap,
                                       double p_scale) {
  const auto& s = snap.state;
  if (s.x.empty()) return std::nullopt;
  auto frame = field_frame(d);
  if (!frame) return std::nullopt;
  Field fld = make_panel(*frame, fmt::format("Cracks and pressure at t = {}", time_text(s.time)));
  // Pre-fracture particles grey, then the pressure (a disc per pressurised
  // particle, area ∝ p on the run's one scale), then the cracks on top.
  const Style band = fill_style(kLightGrey, kLightGrey, 0.3);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (s.in_band[i]) fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), fld.R(s.radius[i]), band);
  }
  Style dot = fill_style(Rgb{110, 160, 215}, kBlack, 0.0);
  dot.stroke = false;
  dot.opacity = 0.55;
  const double rmax_px = std::max(1.3 * fld.R(mean_radius(snap)), 3.0);
  std::size_t np = 0;
  if (p_scale > 0.0) {
    std::size_t pressurised = 0;
    for (double p : s.pressure) pressurised += p > 0.0;
    const std::size_t stride = pressurised > 30000 ? pressurised / 30000 + 1 : 1;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!(s.pressure[i] > 0.0)) continue;
      if (np++ % stride != 0) continue;
      fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), rmax_px * std::sqrt(std::min(s.pressure[i] / p_scale, 1.0)), dot);
    }
  }
  draw_context(fld, run, *frame);
  // The cracks are stored in time order and the state counts those made by its time.
  const std::size_t made = std::min<std::size_t>(static_cast<std::size_t>(s.cracks), d.cracks.size());
  std::int64_t nt = 0, ns = 0;
  for (std::size_t i = 0; i < made; ++i) {
    const engine::Crack& c = d.cracks[i];
    const bool shear = c.type == engine::CrackType::shear;
    (shear ? ns : nt) += 1;
    draw_crack(fld, c, crack_style(c.type), shear);
  }
  PanelKey key{fld};
  double y = key.start(0);
  fld.d.line(key.x, y, key.x + 18, y, crack_style(engine::CrackType::tensile));
  key.entry(fmt::format("tensile crack ({})", nt), 150);
  fld.d.line(key.x, y, key.x + 18, y, crack_style(engine::CrackType::shear));
  fld.d.rect(key.x + 7, y - 2, 4, 4, fill_style(kVermilion, kVermilion, 0.5));
  key.entry(fmt::format("shear crack ({})", ns), 150);
  y = key.start(1);
  if (p_scale > 0.0) {
    fld.d.circle(key.x + 9, y, rmax_px, dot);
    key.entry(fmt::format("{} MPa (run's largest); area ∝ p", mpa(p_scale / 1e6)), 300);
  } else {
    key.entry("no fluid pressure stored", 300);
  }
  return std::move(fld.d);
}

std::optional<Drawing> event_tensor_figure(const RunInfo& run, const RunDetail& d) {
  if (d.events.empty()) return std::nullopt;
  auto frame = field_frame(d);
  if (!frame) return std::nullopt;
  Field fld = make_panel(*frame, "Events and their moment tensors");
  draw_cracks(fld, d, *frame, true);
  draw_context(fld, run, *frame);
  double vmax = 0.0, m0 = d.events.front().mw, m1 = m0;
  for (const auto& e : d.events) {
    for (const PrincipalAxis& a : principal_axes(e)) vmax = std::max(vmax, std::fabs(a.value));
    m0 = std::min(m0, e.mw);
    m1 = std::max(m1, e.mw);
  }
  auto size = [&](double mw) { return m1 > m0 ? 6.0 + 8.0 * (mw - m0) / (m1 - m0) : 9.0; };
  const double lmax = 22.0;
  // Each event: its source type's marker (open, size by Mw) at the centroid
  // and its tensor's principal axes on top.
  for (const auto& e : d.events) {
    const Rgb c = type_colour(e.type);
    const double x = fld.X(e.x_m), y = fld.Y(e.y_m);
    draw_marker(fld.d, type_marker(e.type), x, y, size(e.mw), c, false);
    const Style tension = stroke_style(c, 1.5), compression = stroke_style(c, 1.5, {4.0, 2.0});
    for (const PrincipalAxis& a : principal_axes(e)) {
      if (!(vmax > 0.0) || a.value == 0.0) continue;
      draw_principal_axis(fld.d, x, y, a, std::max(lmax * std::fabs(a.value) / vmax, 3.0), tension, compression);
    }
  }
  PanelKey key{fld};
  double y = key.start(0);
  for (const char* t : kEventTypes) {
    const auto n = std::count_if(d.events.begin(), d.events.end(), [&](const EventRow& e) { return e.type == t; });
    draw_marker(fld.d, type_marker(t), key.x + 9, y, 9.0, type_colour(t), false);
    key.entry(fmt::format("{} ({})", t, n), 118);
  }
  y = key.start(1);
  draw_arrow(fld.d, key.x, y, key.x + 18, y, stroke_style(kDarkGrey, 1.5));
  key.entry("T axis", 80);
  draw_arrow(fld.d, key.x + 18, y, key.x, y, stroke_style(kDarkGrey, 1.5, {4.0, 2.0}));
  key.entry("P axis", 80);
  fld.d.text(key.x, y + 4,
             m1 > m0 ? fmt::format("Mw {:.2f} to {:.2f}", m0, m1) : fmt::format("Mw {:.2f}", m0), 12);
  return std::move(fld.d);
}

std::optional<double> breakdown_time(const std::vector<TimeRow>& ts, double breakdown_Pa) {
  if (!(breakdown_Pa > 0.0)) return std::nullopt;
  // The engine's rule (simulation.cpp) read on the samples: the highest
  // sample before the pressure first falls below 90 % of the breakdown
  // pressure after reaching it.
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const double p = ts[i].injection_pressure_Pa;
    if (best && p < 0.9 * breakdown_Pa) break;
    if (p >= 0.9 * breakdown_Pa && (!best || p > ts[*best].injection_pressure_Pa)) best = i;
  }
  if (!best) return std::nullopt;
  return ts[*best].t_s;
}

std::optional<Drawing> pressure_time_figure(const RunDetail& d, const PressureMarks& marks) {
  if (d.timeseries.size() < 2) return std::nullopt;
  double t0 = d.timeseries.front().t_s, t1 = t0, pmax = 0.0;
  for (const auto& s : d.timeseries) {
    t0 = std::min(t0, s.t_s);
    t1 = std::max(t1, s.t_s);
    pmax = std::max(pmax, s.injection_pressure_Pa / 1e6);
  }
  if (marks.breakdown_Pa) pmax = std::max(pmax, *marks.breakdown_Pa / 1e6);
  double tl = t0, th = t1, plo = 0.0, phi = std::max(pmax * 1.1, 0.1);
  nice_range(tl, th);
  nice_range(plo, phi);
  const double left = 72, top = 40, w = kPanel, h = kPanel * 0.75;
  const std::size_t rows = 1 + (marks.breakdown_Pa ? 1 : 0) + marks.arrivals.size() + (marks.snapshot_times.empty() ? 0 : 1);
  Drawing dr(left + w + kPanelRight + 40, top + h + 58 + 20.0 * static_cast<double>(rows));
  Axes a = Axes::make(left, top, w, h, tl, th, 0.0, phi);
  draw_axes(dr, a, "time since injection start t (s)", "borehole pressure (MPa)", "Pressure against time");
  const Style line = stroke_style(kBlack, 1.8), bd = stroke_style(kVermilion, 1.4, {2.0, 3.0}),
              arr = stroke_style(kBlue, 1.6, {6.0, 3.0}), snap = stroke_style(kGrey, 1.0, {1.0, 3.0});
  // Snapshot times: faint verticals, so the panels beside read against the curve.
  for (double t : marks.snapshot_times) {
    if (t >= tl && t <= th) dr.line(a.x(t), a.top, a.x(t), a.top + a.height, snap);
  }
  std::vector<std::pair<double, double>> pts;
  for (const auto& row : d.timeseries) pts.emplace_back(a.x(row.t_s), a.y(row.injection_pressure_Pa / 1e6));
  dr.polyline(pts, false, line);
  double ky = a.top + a.height + 58 + 4;
  auto key = [&](const Style& s, const std::string& text) {
    dr.line(left - 40, ky, left - 22, ky, s);
    dr.text(left - 16, ky + 4, text, 12);
    ky += 20;
  };
  key(line, "borehole (injection) pressure");
  if (marks.breakdown_Pa) {
    const double pb = *marks.breakdown_Pa / 1e6;
    dr.line(a.left, a.y(pb), a.left + a.width, a.y(pb), bd);
    std::string text = fmt::format("breakdown {} MPa", mpa(pb));
    if (auto tb = breakdown_time(d.timeseries, *marks.breakdown_Pa)) {
      draw_marker(dr, Marker::diamond, a.x(*tb), a.y(pb), 10.0, kVermilion, true);
      text += fmt::format(" at t ≈ {}", time_text(*tb));
      dr.polyline({{left - 31, ky - 6}, {left - 25, ky}, {left - 31, ky + 6}, {left - 37, ky}}, true,
                  fill_style(kVermilion, kBlack, 1.0));
    }
    key(bd, text);
  }
  for (const auto& [k, t] : marks.arrivals) {
    if (t >= tl && t <= th) dr.line(a.x(t), a.top, a.x(t), a.top + a.height, arr);
    key(arr, marks.arrivals.size() > 1 ? fmt::format("arrival at pre-fracture {}, t = {}", k, time_text(t))
                                       : fmt::format("arrival at the pre-fracture, t = {}", time_text(t)));
  }
  if (!marks.snapshot_times.empty()) key(snap, "time of a crack-and-pressure panel");
  return dr;
}

std::optional<Drawing> crack_count_figure(const RunDetail& d) {
  if (d.timeseries.size() < 2) return std::nullopt;
  double t0 = d.timeseries.front().t_s, t1 = t0, cmax = 0.0;
  for (const auto& s : d.timeseries) {
    t0 = std::min(t0, s.t_s);
    t1 = std::max(t1, s.t_s);
    cmax = std::max(cmax, static_cast<double>(s.cracks_tensile + s.cracks_shear));
  }
  double tl = t0, th = t1, clo = 0.0, chi = std::max(cmax * 1.1, 1.0);
  nice_range(tl, th);
  nice_range(clo, chi);
  const double left = 72, top = 40, w = kPanel, h = kPanel * 0.75;
  Drawing dr(left + w + kPanelRight + 40, top + h + 58 + 24);
  Axes a = Axes::make(left, top, w, h, tl, th, 0.0, chi);
  draw_axes(dr, a, "time since injection start t (s)", "cumulative cracks (-)", "Cracks against time");
  const Style st = stroke_style(Rgb{0, 60, 130}, 1.8), ss = stroke_style(kVermilion, 1.8, {6.0, 3.0}),
              sa = stroke_style(kDarkGrey, 1.4, {2.0, 2.0});
  auto series = [&](auto value, const Style& s) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& row : d.timeseries) pts.emplace_back(a.x(row.t_s), a.y(value(row)));
    dr.polyline(pts, false, s);
  };
  series([](const TimeRow& r) { return static_cast<double>(r.cracks_tensile); }, st);
  series([](const TimeRow& r) { return static_cast<double>(r.cracks_shear); }, ss);
  series([](const TimeRow& r) { return static_cast<double>(r.cracks_tensile + r.cracks_shear); }, sa);
  double kx = left - 40;
  const double ky = a.top + a.height + 58 + 4;
  for (const auto& [s, label] : {std::pair{st, "tensile"}, std::pair{ss, "shear"}, std::pair{sa, "total"}}) {
    dr.line(kx, ky, kx + 18, ky, s);
    dr.text(kx + 24, ky + 4, label, 12);
    kx += 110;
  }
  return dr;
}

std::optional<Drawing> field_events_figure(const RunInfo& run, const RunDetail& d, double injection_start_s) {
  if (d.events.empty()) return std::nullopt;
  auto frame = activity_frame(run, d, injection_start_s);
  if (!frame) return std::nullopt;
  Field fld = make_field(*frame, "Events over cracks and fluid pressure");
  double pmax = 0.0, rmean = 0.0;
  if (d.snapshot) {
    const auto& s = d.snapshot->state;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      rmean += s.radius[i];
      if (std::isfinite(s.pressure[i])) pmax = std::max(pmax, s.pressure[i]);
    }
    if (!s.x.empty()) rmean /= static_cast<double>(s.x.size());
    Style dot = fill_style(Rgb{120, 160, 210}, kBlack, 0.0);
    dot.stroke = false;
    dot.opacity = 0.35;
    const double rmax_px = std::max(1.3 * fld.R(rmean), 3.0);
    for (std::size_t i = 0; pmax > 0.0 && i < s.x.size(); ++i) {
      if (!(s.pressure[i] > 0.0) || !in_frame(*frame, s.x[i], s.y[i], s.radius[i])) continue;
      fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), rmax_px * std::sqrt(s.pressure[i] / pmax), dot);
    }
  }
  draw_cracks(fld, d, *frame, false);
  draw_context(fld, run, *frame);
  double m0 = d.events.front().mw, m1 = m0;
  for (const auto& e : d.events) {
    m0 = std::min(m0, e.mw);
    m1 = std::max(m1, e.mw);
  }
  auto size = [&](double mw) { return m1 > m0 ? 7.0 + 10.0 * (mw - m0) / (m1 - m0) : 10.0; };
  std::vector<const EventRow*> order;
  for (const auto& e : d.events) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const EventRow* a, const EventRow* b) { return a->mw > b->mw; });
  for (const EventRow* e : order) {
    draw_marker(fld.d, type_marker(e->type), fld.X(e->x_m), fld.Y(e->y_m), size(e->mw), type_colour(e->type), true);
  }
  double ly = type_legend(fld, fld.ax.top + 12, d);
  for (double mw : {m1, m0}) {
    draw_marker(fld.d, Marker::circle, fld.legend_x() + 8, ly, size(mw), kDarkGrey, false);
    ly = legend_row(fld, ly - 4, fmt::format("Mw {:.2f}", mw)) + 8;
    if (m1 == m0) break;
  }
  ly = legend_row(fld, ly, "cracks: dark lines") + 2;
  if (pmax > 0.0) {
    ly = legend_row(fld, ly, "pressure: area ∝ p,");
    ly = legend_row(fld, ly - 4, fmt::format("max {} MPa", mpa(pmax / 1e6)));
    legend_row(fld, ly - 4, fmt::format("at t = {:.4g} s", d.snapshot->state.time));
  }
  return std::move(fld.d);
}

std::optional<Drawing> field_sources_figure(const RunInfo& run, const RunDetail& d, double injection_start_s) {
  if (d.events.empty()) return std::nullopt;
  auto frame = activity_frame(run, d, injection_start_s);
  if (!frame) return std::nullopt;
  Field fld = make_field(*frame, "Shear and tensile events: moment tensors");
  draw_cracks(fld, d, *frame, true);
  draw_context(fld, run, *frame);
  double vmax = 0.0;
  for (const auto& e : d.events) {
    for (const PrincipalAxis& a : principal_axes(e)) vmax = std::max(vmax, std::fabs(a.value));
  }
  const double lmax = 24.0;
  for (const auto& e : d.events) {
    const Rgb c = type_colour(e.type);
    const Style tension = stroke_style(c, 1.6), compression = stroke_style(c, 1.6, {4.0, 2.0});
    for (const PrincipalAxis& a : principal_axes(e)) {
      if (!(vmax > 0.0) || a.value == 0.0) continue;
      draw_principal_axis(fld.d, fld.X(e.x_m), fld.Y(e.y_m), a, std::max(lmax * std::fabs(a.value) / vmax, 3.0),
                          tension, compression);
    }
  }
  double ly = type_legend(fld, fld.ax.top + 12, d) + 6;
  const double lx = fld.legend_x();
  draw_arrow(fld.d, lx, ly, lx + 18, ly, stroke_style(kDarkGrey, 1.6));
  ly = legend_row(fld, ly - 4, "tension (T) axis") + 6;
  draw_arrow(fld.d, lx + 18, ly, lx, ly, stroke_style(kDarkGrey, 1.6, {4.0, 2.0}));
  ly = legend_row(fld, ly - 4, "compression (P) axis") + 6;
  ly = legend_row(fld, ly, "length ∝ |eigenvalue|");
  legend_row(fld, ly, fmt::format("max {:.3g} N·m/m", vmax));
  return std::move(fld.d);
}

std::optional<LargestEvent> largest_event_figure(const RunDetail& d,
                                                 const std::vector<db::StateSnapshot>& states,
                                                 double injection_start_s, double time_scale) {
  if (d.events.empty() || states.empty()) return std::nullopt;
  const EventRow& e = *std::max_element(d.events.begin(), d.events.end(),
                                        [](const EventRow& a, const EventRow& b) { return a.mw < b.mw; });
  // The state stored nearest the event (state times count from the injection's start).
  const double t_event = e.time_s - injection_start_s;
  const db::StateSnapshot* near = &states.front();
  for (const auto& s : states) {
    if (std::fabs(s.state.time - t_event) < std::fabs(near->state.time - t_event)) near = &s;
  }
  const auto& s = near->state;
  if (s.x.empty()) return std::nullopt;
  double rmean = 0.0;
  for (double r : s.radius) rmean += r;
  rmean /= static_cast<double>(s.x.size());
  // A window of 10 mean diameters each side of the centroid: the source and
  // its neighbours at a readable scale.
  const double half = 20.0 * rmean;
  // (No band outline or borehole: they reach past the window; the band's
  // particles are shaded.)
  const Frame f{e.x_m - half, e.x_m + half, e.y_m - half, e.y_m + half};
  Field fld = make_field(f, fmt::format("Largest event, Mw {:.2f} ({})", e.mw, e.type));
  auto inside = [&](double x, double y, double r = 0.0) { return in_frame(f, x, y, r); };
  double vmax = 0.0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (inside(s.x[i], s.y[i])) vmax = std::max(vmax, std::hypot(s.vx[i], s.vy[i]));
  }
  const Style outline = stroke_style(Rgb{200, 200, 200}, 0.6);
  const Style band = fill_style(kLightGrey, kLightGrey, 0.3);
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!inside(s.x[i], s.y[i], s.radius[i])) continue;
    fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), fld.R(s.radius[i]), s.in_band[i] ? band : outline);
  }
  // Cracks of the event's time window strong, others faint: crack and event
  // times are injected time, the duration mechanical (the window spans
  // duration x time_scale of injected time).
  const double window = e.duration_s * time_scale;
  const Style tensile = stroke_style(kBlue, 2.2), shear = stroke_style(kVermilion, 2.2);
  const Style faint_t = stroke_style(Rgb{150, 190, 225}, 1.0), faint_s = stroke_style(Rgb{240, 175, 140}, 1.0);
  std::size_t in_window = 0;
  for (const auto& c : d.cracks) {
    if (!inside(c.x, c.y)) continue;
    const bool now = c.time >= e.time_s && c.time <= e.time_s + window;
    in_window += now;
    double hl = std::max(0.5 * fld.R(c.size), 2.0);
    double x = fld.X(c.x), y = fld.Y(c.y), dx = hl * std::cos(c.angle), dy = -hl * std::sin(c.angle);
    const bool sh = c.type == engine::CrackType::shear;
    fld.d.line(x - dx, y - dy, x + dx, y + dy, now ? (sh ? shear : tensile) : (sh ? faint_s : faint_t));
  }
  // Particle velocities: arrows, the fastest 0.8 of a mean diameter long.
  const Style vel = stroke_style(kDarkGrey, 1.0);
  const double vlen = 1.6 * fld.R(rmean);
  for (std::size_t i = 0; vmax > 0.0 && i < s.x.size(); ++i) {
    if (!inside(s.x[i], s.y[i], s.radius[i])) continue;
    const double v = std::hypot(s.vx[i], s.vy[i]);
    if (!(v > 0.0)) continue;
    const double l = vlen * v / vmax, x = fld.X(s.x[i]), y = fld.Y(s.y[i]);
    if (l < 10.0) {  // too short for a head
      fld.d.line(x, y, x + l * s.vx[i] / v, y - l * s.vy[i] / v, vel);
    } else {
      draw_arrow(fld.d, x, y, x + l * s.vx[i] / v, y - l * s.vy[i] / v, vel);
    }
  }
  // The event: its centroid and moment tensor.
  const Rgb c = type_colour(e.type);
  double amax = 0.0;
  for (const PrincipalAxis& a : principal_axes(e)) amax = std::max(amax, std::fabs(a.value));
  for (const PrincipalAxis& a : principal_axes(e)) {
    if (!(amax > 0.0) || a.value == 0.0) continue;
    draw_principal_axis(fld.d, fld.X(e.x_m), fld.Y(e.y_m), a, std::max(40.0 * std::fabs(a.value) / amax, 4.0),
                        stroke_style(c, 2.4), stroke_style(c, 2.4, {5.0, 3.0}));
  }
  draw_marker(fld.d, type_marker(e.type), fld.X(e.x_m), fld.Y(e.y_m), 12.0, c, false);
  double ly = fld.ax.top + 12, lx = fld.legend_x();
  draw_arrow(fld.d, lx, ly, lx + 18, ly, vel);
  ly = legend_row(fld, ly - 4, "particle velocity,");
  ly = legend_row(fld, ly - 4, fmt::format("max {:.3g} m/s,", vmax));
  // The state and the event apart: how far the velocities are from the
  // event's moment (both injected time since the injection began).
  const bool within = s.time >= t_event && s.time <= t_event + window;
  ly = legend_row(fld, ly - 4, fmt::format("state at t = {:.4g} s,", s.time));
  ly = legend_row(fld, ly - 4, fmt::format("event at {:.4g} s:", t_event));
  ly = legend_row(fld, ly - 4,
                  within ? std::string("state within the event")
                         : fmt::format("state {:.4g} s {} it", std::fabs(s.time - t_event),
                                       s.time > t_event ? "after" : "before")) + 4;
  fld.d.line(lx, ly, lx + 16, ly, tensile);
  ly = legend_row(fld, ly - 4, "crack in the event's window") + 4;
  fld.d.line(lx, ly, lx + 16, ly, faint_t);
  ly = legend_row(fld, ly - 4, "other crack") + 4;
  draw_arrow(fld.d, lx, ly, lx + 18, ly, stroke_style(c, 2.4));
  ly = legend_row(fld, ly - 4, "event T axis (P dashed)") + 4;
  ly = legend_row(fld, ly, fmt::format("M0 {:.3g} N·m/m", e.m0));
  legend_row(fld, ly - 4, fmt::format("duration {:.3g} s", e.duration_s));
  return LargestEvent{std::move(fld.d), e, s.time, t_event, window, in_window};
}

std::optional<Drawing> magnitude_frequency_figure(const std::vector<MagnitudeRow>& bins, double b_value,
                                                  double b_a, double b_mc) {
  if (bins.empty()) return std::nullopt;
  Drawing dr(560, 380);
  double m0 = bins.front().mw - 0.05, m1 = bins.back().mw + 0.05;
  double nmax = 1.0;
  for (const auto& b : bins) nmax = std::max(nmax, static_cast<double>(b.cumulative));
  double lo = m0, hi = m1, ylo = 0.0, yhi = std::ceil(std::log10(nmax) + 0.2);
  nice_range(lo, hi);
  Axes a = Axes::make(72, 40, 330, 280, lo, hi, ylo, yhi);
  draw_axes(dr, a, "moment magnitude Mw (-)", "log10 N (-)", "Magnitude-frequency");
  for (const auto& b : bins) {
    if (b.cumulative > 0) {
      draw_marker(dr, Marker::circle, a.x(b.mw), a.y(std::log10(static_cast<double>(b.cumulative))), 7.0, kBlack, true);
    }
    if (b.count > 0) {
      draw_marker(dr, Marker::square, a.x(b.mw), a.y(std::log10(static_cast<double>(b.count))), 6.0, kBlue, false);
    }
  }
  double ly = a.top + 14, lx = a.left + a.width + 20;
  draw_marker(dr, Marker::circle, lx + 6, ly - 4, 7.0, kBlack, true);
  dr.text(lx + 18, ly, "N at or above Mw", 12);
  ly += 20;
  draw_marker(dr, Marker::square, lx + 6, ly - 4, 6.0, kBlue, false);
  dr.text(lx + 18, ly, "N in the bin (0.1)", 12);
  ly += 20;
  if (std::isfinite(b_value) && std::isfinite(b_a) && std::isfinite(b_mc)) {
    // log10 N = a - b (M - Mc): a is log10 N at Mc.
    const double x0 = b_mc, x1 = m1;
    const Style fit = stroke_style(kVermilion, 1.8, {6.0, 3.0});
    dr.line(a.x(x0), a.y(b_a), a.x(x1), a.y(b_a - b_value * (x1 - x0)), fit);
    dr.line(lx, ly - 4, lx + 14, ly - 4, fit);
    dr.text(lx + 18, ly, fmt::format("fit b = {:.2f},", b_value), 12);
    dr.text(lx + 18, ly + 16, fmt::format("Mc {:.1f}", b_mc), 12);
  } else {
    dr.text(lx, ly, "no b-value fit", 12);
    dr.text(lx, ly + 16, "(under 50 events", 12);
    dr.text(lx, ly + 32, "above Mc)", 12);
  }
  return dr;
}

}  // namespace fracmap::report
