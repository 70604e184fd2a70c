#include "report/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <tuple>

#include <fmt/format.h>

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
  double X(double x) const { return ax.x(x * 1e3); }
  double Y(double y) const { return ax.y(y * 1e3); }
  double R(double r) const { return r * px_per_m; }
  double legend_x() const { return ax.left + ax.width + 20; }
};

Field make_field(const Frame& f, const std::string& title) {
  const double size = 440.0;
  double wx = f.x1 - f.x0, wy = f.y1 - f.y0;
  double ppm = std::min(size / wx, size / wy);
  double pw = wx * ppm, ph = wy * ppm;
  const double left = 72, top = 40;
  Field fld{Drawing(left + pw + 220, top + ph + 58), {}, ppm};
  fld.ax = Axes::make(left, top, pw, ph, f.x0 * 1e3, f.x1 * 1e3, f.y0 * 1e3, f.y1 * 1e3);
  draw_axes(fld.d, fld.ax, "x (mm)", "y (mm)", title, false);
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

std::vector<MapPanel> map_panels(const std::vector<MapRow>& rows) {
  std::map<std::tuple<double, double, std::string>, MapPanel> by;
  for (const auto& r : rows) {
    auto& p = by[{r.alpha, r.beta, r.fidelity}];
    p.alpha = r.alpha;
    p.beta = r.beta;
    p.fidelity = r.fidelity;
    p.rows.push_back(r);
  }
  std::vector<MapPanel> out;
  for (auto& [k, p] : by) out.push_back(std::move(p));
  return out;
}

Drawing map_figure(const MapPanel& panel, const CriteriaInputs& in) {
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
  draw_axes(d, ax, "approach angle θ (deg)", "Δσ = σH − σh (MPa)",
            fmt::format("α = {:g}, β = {:g}, fidelity {}", panel.alpha, panel.beta,
                        panel.fidelity.empty() ? "?" : panel.fidelity));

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

  // Symbols; replicates at one (theta, dsigma) are spread sideways.
  std::map<std::pair<long, long>, int> at, seen;
  auto key = [](const MapRow& r) {
    return std::pair{std::lround(r.theta_deg * 1e3), std::lround(r.dsigma_MPa * 1e3)};
  };
  for (const auto& r : panel.rows) ++at[key(r)];
  for (const auto& r : panel.rows) {
    CellStyle cs = cell_style(r);
    int n = at[key(r)], k = seen[key(r)]++;
    double x = ax.x(r.theta_deg) + (k - 0.5 * (n - 1)) * 13.0;
    double y = ax.y(r.dsigma_MPa);
    std::string title = fmt::format(
        "point {}: θ = {:g}°, σH = {:g} MPa, σh = {:g} MPa, Δσ = {:g} MPa, seed {}: {}{}{}{} [{}]",
        r.point, r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa, r.dsigma_MPa, r.seed, cs.label,
        r.subtype.empty() ? "" : " / ", r.subtype, r.crossed_later ? ", crossed later" : "", r.run_id);
    d.begin_group({"map-symbol",
                   {{"run", r.run_id}, {"class", cs.key}, {"point", std::to_string(r.point)},
                    {"status", r.status}},
                   title});
    draw_marker(d, cs.marker, x, y, 11.0, cs.colour, cs.filled);
    std::string letter = subtype_letter(r.subtype);
    if (r.crossed_later) letter += "x";
    if (!letter.empty()) {
      d.text(Text{x + 7, y - 6, letter, 11, Anchor::start, 0.0, true, kBlack});
    }
    d.end_group();
  }

  // Legend.
  double lx = left + pw + 24, ly = top + 6;
  d.text(Text{lx, ly, "outcome", 13, Anchor::start, 0.0, true, kBlack});
  ly += 20;
  for (const char* k : {"cross", "dilate", "arrest", "undecided", "not_reached", "failed", "pending"}) {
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
  ly += 26;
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

// --- per run ----------------------------------------------------------------

std::optional<Drawing> crack_field_figure(const RunInfo& run, const RunDetail& d) {
  auto frame = field_frame(d);
  if (!frame || (d.cracks.empty() && !d.snapshot)) return std::nullopt;
  Field fld = make_field(*frame, "Cracks");
  if (d.snapshot) {
    const auto& s = d.snapshot->state;
    const bool outlines = s.x.size() <= 30000;
    Style band = fill_style(kLightGrey, kLightGrey, 0.3);
    Style plain = stroke_style(Rgb{225, 225, 225}, 0.4);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (s.in_band[i]) {
        fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), fld.R(s.radius[i]), band);
      } else if (outlines) {
        fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), fld.R(s.radius[i]), plain);
      }
    }
  }
  draw_context(fld, run, *frame);
  const Style tensile = stroke_style(kBlue, 1.6);
  const Style shear_line = stroke_style(kVermilion, 1.6);
  const Style shear_box = fill_style(kVermilion, kVermilion, 0.5);
  std::int64_t nt = 0, ns = 0;
  for (const auto& c : d.cracks) {
    double half = std::max(0.5 * fld.R(c.size), 2.0);
    double x = fld.X(c.x), y = fld.Y(c.y);
    double dx = half * std::cos(c.angle), dy = -half * std::sin(c.angle);
    if (c.type == engine::CrackType::shear) {
      ++ns;
      fld.d.line(x - dx, y - dy, x + dx, y + dy, shear_line);
      fld.d.rect(x - 2, y - 2, 4, 4, shear_box);
    } else {
      ++nt;
      fld.d.line(x - dx, y - dy, x + dx, y + dy, tensile);
    }
  }
  double ly = fld.ax.top + 8, lx = fld.legend_x();
  fld.d.line(lx, ly, lx + 16, ly, tensile);
  ly = legend_row(fld, ly - 4, fmt::format("tensile crack ({})", nt)) + 4;
  fld.d.line(lx, ly, lx + 16, ly, shear_line);
  fld.d.rect(lx + 6, ly - 2, 4, 4, shear_box);
  ly = legend_row(fld, ly - 4, fmt::format("shear crack ({})", ns)) + 4;
  fld.d.circle(lx + 8, ly, 5, fill_style(kLightGrey, kLightGrey, 0.3));
  ly = legend_row(fld, ly - 4, "pre-fracture particle") + 4;
  fld.d.line(lx, ly, lx + 16, ly, stroke_style(kDarkGrey, 1.0, {5.0, 3.0}));
  ly = legend_row(fld, ly - 4, "pre-fracture band") + 4;
  fld.d.circle(lx + 8, ly, 5, fill_style(kWhite, kBlack, 1.5));
  ly = legend_row(fld, ly - 4, "borehole");
  if (d.snapshot) {
    legend_row(fld, ly + 6, fmt::format("particles at t = {:.3g} s", d.snapshot->state.time));
  }
  return std::move(fld.d);
}

std::optional<Drawing> pressure_field_figure(const RunInfo& run, const RunDetail& d) {
  if (!d.snapshot) return std::nullopt;
  const auto& s = d.snapshot->state;
  double pmax = 0.0, rmean = 0.0;
  std::size_t np = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    rmean += s.radius[i];
    if (s.pressure[i] > 0.0) {
      ++np;
      pmax = std::max(pmax, s.pressure[i]);
    }
  }
  if (np == 0 || !std::isfinite(pmax)) return std::nullopt;
  rmean /= static_cast<double>(s.x.size());
  auto frame = field_frame(d);
  if (!frame) return std::nullopt;
  Field fld = make_field(*frame, fmt::format("Fluid pressure at t = {:.3g} s", s.time));
  const double rmax_px = std::max(1.3 * fld.R(rmean), 3.0);
  Style dot = fill_style(kBlue, kBlue, 0.0);
  dot.stroke = false;
  dot.opacity = 0.6;
  std::size_t stride = np > 30000 ? np / 30000 + 1 : 1, k = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!(s.pressure[i] > 0.0)) continue;
    if (k++ % stride != 0) continue;
    fld.d.circle(fld.X(s.x[i]), fld.Y(s.y[i]), rmax_px * std::sqrt(s.pressure[i] / pmax), dot);
  }
  draw_context(fld, run, *frame);
  double ly = fld.ax.top + 10, lx = fld.legend_x();
  fld.d.text(Text{lx, ly, "pressure (area ∝ p)", 12, Anchor::start, 0.0, true, kBlack});
  ly += 22;
  for (double f : {1.0, 0.5, 0.1}) {
    fld.d.circle(lx + 8, ly - 4, rmax_px * std::sqrt(f), dot);
    ly = legend_row(fld, ly - 4, fmt::format("{} MPa", mpa(f * pmax / 1e6))) + 6;
  }
  legend_row(fld, ly, fmt::format("{} pressurised particles", np));
  return std::move(fld.d);
}

std::optional<Drawing> events_figure(const RunInfo& run, const RunDetail& d) {
  if (d.events.empty()) return std::nullopt;
  auto frame = field_frame(d);
  if (!frame) return std::nullopt;
  Field fld = make_field(*frame, "Seismic events");
  draw_context(fld, run, *frame);
  double t0 = d.events.front().time_s, t1 = t0, m0 = d.events.front().mw, m1 = m0;
  for (const auto& e : d.events) {
    t0 = std::min(t0, e.time_s);
    t1 = std::max(t1, e.time_s);
    m0 = std::min(m0, e.mw);
    m1 = std::max(m1, e.mw);
  }
  auto radius = [&](double mw) { return m1 > m0 ? 3.0 + 9.0 * (mw - m0) / (m1 - m0) : 6.0; };
  // Largest first so small events stay visible on top.
  std::vector<const EventRow*> order;
  for (const auto& e : d.events) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(),
                   [](const EventRow* a, const EventRow* b) { return a->mw > b->mw; });
  for (const EventRow* e : order) {
    double t = t1 > t0 ? (e->time_s - t0) / (t1 - t0) : 0.5;
    Style s = fill_style(viridis(t), kBlack, 0.8);
    s.opacity = 0.85;
    fld.d.circle(fld.X(e->x_m), fld.Y(e->y_m), radius(e->mw), s);
  }
  double lx = fld.legend_x();
  draw_colour_bar(fld.d, lx + 30, fld.ax.top + 10, 14, 150, t0, t1, "time (s)");
  double ly = fld.ax.top + 190;
  fld.d.text(Text{lx, ly, "magnitude Mw", 12, Anchor::start, 0.0, true, kBlack});
  ly += 24;
  for (double mw : {m1, 0.5 * (m0 + m1), m0}) {
    fld.d.circle(lx + 10, ly - 4, radius(mw), stroke_style(kBlack));
    fld.d.text(lx + 30, ly, fmt::format("{:.2f}", mw), 12);
    ly += 30;
    if (m1 == m0) break;
  }
  legend_row(fld, ly, fmt::format("{} events", d.events.size()));
  return std::move(fld.d);
}

std::optional<Drawing> moment_tensor_figure(const RunInfo& run, const RunDetail& d) {
  if (d.events.empty()) return std::nullopt;
  auto frame = field_frame(d);
  if (!frame) return std::nullopt;
  Field fld = make_field(*frame, "Moment tensors (principal axes)");
  draw_context(fld, run, *frame);
  struct Axis {
    double x, y, ux, uy, value;
  };
  std::vector<Axis> axes;
  double vmax = 0.0;
  for (const auto& e : d.events) {
    // Eigen-decomposition of the symmetric 2x2 tensor.
    double mean = 0.5 * (e.m11 + e.m22), diff = 0.5 * (e.m11 - e.m22);
    double rad = std::hypot(diff, e.m12);
    double phi = 0.5 * std::atan2(2.0 * e.m12, e.m11 - e.m22);
    double l1 = mean + rad, l2 = mean - rad;
    axes.push_back({e.x_m, e.y_m, std::cos(phi), std::sin(phi), l1});
    axes.push_back({e.x_m, e.y_m, -std::sin(phi), std::cos(phi), l2});
    vmax = std::max({vmax, std::fabs(l1), std::fabs(l2)});
  }
  const double lmax = 26.0;
  const Style tension = stroke_style(kBlue, 1.8);
  const Style compression = stroke_style(kVermilion, 1.8, {4.0, 2.0});
  auto arrow = [&](double xa, double ya, double xb, double yb, const Style& s) {
    fld.d.line(xa, ya, xb, yb, s);
    double ang = std::atan2(yb - ya, xb - xa), h = 6.0;
    Style head = fill_style(s.stroke_colour, s.stroke_colour, 1.0);
    fld.d.polyline({{xb, yb},
                    {xb - h * std::cos(ang - 0.45), yb - h * std::sin(ang - 0.45)},
                    {xb - h * std::cos(ang + 0.45), yb - h * std::sin(ang + 0.45)}},
                   true, head);
  };
  for (const auto& a : axes) {
    if (!(vmax > 0.0) || a.value == 0.0) continue;
    double len = std::max(lmax * std::fabs(a.value) / vmax, 3.0);
    double x = fld.X(a.x), y = fld.Y(a.y);
    double dx = len * a.ux, dy = -len * a.uy;
    if (a.value > 0.0) {  // tension axis: arrows point outwards
      arrow(x, y, x + dx, y + dy, tension);
      arrow(x, y, x - dx, y - dy, tension);
    } else {  // compression axis: arrows point inwards
      arrow(x + dx, y + dy, x, y, compression);
      arrow(x - dx, y - dy, x, y, compression);
    }
  }
  double lx = fld.legend_x(), ly = fld.ax.top + 10;
  arrow(lx, ly, lx + 18, ly, tension);
  ly = legend_row(fld, ly - 4, "tension (T) axis") + 6;
  arrow(lx + 18, ly, lx, ly, compression);
  ly = legend_row(fld, ly - 4, "compression (P) axis") + 6;
  ly = legend_row(fld, ly, "length ∝ |eigenvalue|");
  legend_row(fld, ly, fmt::format("max {:.3g} N·m/m", vmax));
  return std::move(fld.d);
}

std::optional<Drawing> history_figure(const RunDetail& d) {
  if (d.timeseries.size() < 2) return std::nullopt;
  Drawing dr(920, 360);
  double t1 = 0.0, t0 = d.timeseries.front().t_s, pmax = 0.0, cmax = 0.0;
  for (const auto& s : d.timeseries) {
    t0 = std::min(t0, s.t_s);
    t1 = std::max(t1, s.t_s);
    pmax = std::max(pmax, s.injection_pressure_Pa / 1e6);
    cmax = std::max(cmax, static_cast<double>(s.cracks_tensile + s.cracks_shear));
  }
  double tl = t0, th = t1, plo = 0.0, phi = std::max(pmax * 1.1, 0.1), clo = 0.0,
         chi = std::max(cmax * 1.1, 1.0);
  nice_range(tl, th);
  nice_range(plo, phi);
  nice_range(clo, chi);
  Axes ap = Axes::make(72, 40, 330, 260, tl, th, 0.0, phi);
  Axes ac = Axes::make(72 + 330 + 90, 40, 330, 260, tl, th, 0.0, chi);
  draw_axes(dr, ap, "time t (s)", "injection pressure (MPa)", "Injection pressure");
  draw_axes(dr, ac, "time t (s)", "cumulative cracks (-)", "Cracks");
  auto series = [&](const Axes& a, auto value, const Style& s, Marker m) {
    std::vector<std::pair<double, double>> pts;
    for (const auto& row : d.timeseries) pts.emplace_back(a.x(row.t_s), a.y(value(row)));
    dr.polyline(pts, false, s);
    std::size_t step = std::max<std::size_t>(1, pts.size() / 12);
    for (std::size_t i = 0; i < pts.size(); i += step) {
      draw_marker(dr, m, pts[i].first, pts[i].second, 7.0, s.stroke_colour,
                  m == Marker::circle);
    }
  };
  series(ap, [](const TimeRow& r) { return r.injection_pressure_Pa / 1e6; },
         stroke_style(kBlack, 1.8), Marker::circle);
  const Style st = stroke_style(kBlue, 1.8), ss = stroke_style(kVermilion, 1.8, {6.0, 3.0}),
              sa = stroke_style(kDarkGrey, 1.4, {2.0, 2.0});
  series(ac, [](const TimeRow& r) { return static_cast<double>(r.cracks_tensile); }, st,
         Marker::circle);
  series(ac, [](const TimeRow& r) { return static_cast<double>(r.cracks_shear); }, ss,
         Marker::square);
  series(ac,
         [](const TimeRow& r) { return static_cast<double>(r.cracks_tensile + r.cracks_shear); },
         sa, Marker::triangle);
  double lx = ac.left + 10, ly = ac.top + 16;
  auto entry = [&](const Style& s, Marker m, const std::string& label) {
    Style bg = fill_style(kWhite, kWhite, 0.0);
    bg.stroke = false;
    dr.rect(lx - 4, ly - 12, 120, 17, bg);
    dr.line(lx, ly - 4, lx + 20, ly - 4, s);
    draw_marker(dr, m, lx + 10, ly - 4, 7.0, s.stroke_colour, m == Marker::circle);
    dr.text(lx + 26, ly, label, 12);
    ly += 17;
  };
  entry(st, Marker::circle, "tensile");
  entry(ss, Marker::square, "shear");
  entry(sa, Marker::triangle, "total");
  return dr;
}

}  // namespace fracmap::report
