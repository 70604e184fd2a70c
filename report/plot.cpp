#include "report/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <fmt/format.h>

namespace fracmap::report {

namespace {
constexpr Rgb kGrid{225, 225, 225};
}

Style stroke_style(Rgb c, double width, std::vector<double> dash) {
  Style s;
  s.stroke_colour = c;
  s.stroke_width = width;
  s.dash = std::move(dash);
  return s;
}

Style fill_style(Rgb fill, Rgb stroke, double width) {
  Style s;
  s.fill = true;
  s.fill_colour = fill;
  s.stroke_colour = stroke;
  s.stroke_width = width;
  return s;
}

static double nice_step(double lo, double hi, int target) {
  double span = hi - lo;
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  double raw = span / std::max(1, target);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double f = raw / mag;
  double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  double step = nice_step(lo, hi, target);
  double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + 1e-9 * step; v += step) {
    out.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
    if (out.size() > 100) break;
  }
  return out;
}

void nice_range(double& lo, double& hi, int target) {
  if (!(hi > lo)) {
    double c = lo;
    double pad = std::fabs(c) > 0.0 ? 0.1 * std::fabs(c) : 1.0;
    lo = c - pad;
    hi = c + pad;
  }
  double step = nice_step(lo, hi, target);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

std::string tick_label(double v, double step) {
  int digits = 0;
  if (step > 0.0 && step < 1.0) digits = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (digits > 6) return fmt::format("{:.2g}", v);
  std::string s = fmt::format("{:.{}f}", v, digits);
  if (!s.empty() && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

Axes Axes::make(double left, double top, double width, double height, double x0, double x1,
                double y0, double y1) {
  Axes a{left, top, width, height, {x0, x1, left, left + width}, {y0, y1, top + height, top}};
  return a;
}

void draw_axes(Drawing& d, const Axes& a, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, bool grid, int xticks, int yticks) {
  auto xt = nice_ticks(a.x.d0, a.x.d1, xticks);
  auto yt = nice_ticks(a.y.d0, a.y.d1, yticks);
  double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  const double bottom = a.top + a.height;
  if (grid) {
    for (double v : xt) d.line(a.x(v), a.top, a.x(v), bottom, stroke_style(kGrid, 0.8));
    for (double v : yt) d.line(a.left, a.y(v), a.left + a.width, a.y(v), stroke_style(kGrid, 0.8));
  }
  d.rect(a.left, a.top, a.width, a.height, stroke_style(kBlack, 1.0));
  for (double v : xt) {
    d.line(a.x(v), bottom, a.x(v), bottom + 5, stroke_style(kBlack));
    d.text(a.x(v), bottom + 18, tick_label(v, xstep), 12, Anchor::middle);
  }
  for (double v : yt) {
    d.line(a.left - 5, a.y(v), a.left, a.y(v), stroke_style(kBlack));
    d.text(a.left - 8, a.y(v) + 4, tick_label(v, ystep), 12, Anchor::end);
  }
  if (!xlabel.empty()) d.text(a.left + 0.5 * a.width, bottom + 38, xlabel, 13, Anchor::middle);
  if (!ylabel.empty()) {
    d.text(Text{a.left - 46, a.top + 0.5 * a.height, ylabel, 13, Anchor::middle, 90.0, false,
                kBlack});
  }
  if (!title.empty()) {
    d.text(Text{a.left, a.top - 10, title, 14, Anchor::start, 0.0, true, kBlack});
  }
}

void draw_marker(Drawing& d, Marker m, double x, double y, double size, Rgb colour, bool filled) {
  const double h = 0.5 * size;
  Style s = filled ? fill_style(colour, kBlack, 1.0) : stroke_style(colour, 2.0);
  switch (m) {
    case Marker::circle: d.circle(x, y, h, s); break;
    case Marker::square: d.rect(x - h, y - h, size, size, s); break;
    case Marker::triangle:
      d.polyline({{x, y - 1.15 * h}, {x + 1.1 * h, y + 0.85 * h}, {x - 1.1 * h, y + 0.85 * h}},
                 true, s);
      break;
    case Marker::triangle_down:
      d.polyline({{x, y + 1.15 * h}, {x + 1.1 * h, y - 0.85 * h}, {x - 1.1 * h, y - 0.85 * h}},
                 true, s);
      break;
    case Marker::diamond:
      d.polyline({{x, y - 1.25 * h}, {x + 1.25 * h, y}, {x, y + 1.25 * h}, {x - 1.25 * h, y}}, true,
                 s);
      break;
    case Marker::x_mark:
      d.line(x - h, y - h, x + h, y + h, stroke_style(colour, 2.5));
      d.line(x - h, y + h, x + h, y - h, stroke_style(colour, 2.5));
      break;
    case Marker::plus:
      d.line(x - h, y, x + h, y, stroke_style(colour, 2.0));
      d.line(x, y - h, x, y + h, stroke_style(colour, 2.0));
      break;
    case Marker::ring_dashed: d.circle(x, y, h, stroke_style(colour, 1.5, {2.0, 2.0})); break;
  }
}

Rgb viridis(double t) {
  // Eleven samples of matplotlib's viridis, linearly interpolated.
  static constexpr std::array<std::array<double, 3>, 11> k{{{68, 1, 84},
                                                            {72, 36, 117},
                                                            {65, 68, 135},
                                                            {53, 95, 141},
                                                            {42, 120, 142},
                                                            {33, 145, 140},
                                                            {34, 168, 132},
                                                            {68, 191, 112},
                                                            {122, 209, 81},
                                                            {189, 223, 38},
                                                            {253, 231, 37}}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * 10.0;
  auto i = static_cast<std::size_t>(std::min(9.0, std::floor(t)));
  double f = t - static_cast<double>(i);
  auto mix = [&](std::size_t c) {
    return static_cast<std::uint8_t>(std::lround(k[i][c] + f * (k[i + 1][c] - k[i][c])));
  };
  return {mix(0), mix(1), mix(2)};
}

void draw_colour_bar(Drawing& d, double x, double y, double w, double h, double v0, double v1,
                     const std::string& label) {
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    double t0 = static_cast<double>(i) / n;
    Style s;
    s.stroke = false;
    s.fill = true;
    s.fill_colour = viridis(t0 + 0.5 / n);
    d.rect(x, y + h * (1.0 - t0 - 1.0 / n), w, h / n + 0.3, s);
  }
  d.rect(x, y, w, h, stroke_style(kBlack));
  double step = std::fabs(v1 - v0) / 4.0;
  d.text(x + w + 4, y + 10, tick_label(v1, step), 11);
  d.text(x + w + 4, y + h, tick_label(v0, step), 11);
  d.text(Text{x - 6, y + 0.5 * h, label, 12, Anchor::middle, 90.0, false, kBlack});
}

}  // namespace fracmap::report
