#include "report/compare.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "report/figures.h"
#include "report/plot.h"
#include "report/report.h"

namespace fracmap::report {

namespace {

struct Side {
  std::vector<CellChange> cells;  // with `a` filled
  std::vector<std::string> keys;
};

Side read_side(ReportData& data, const std::string& study) {
  const std::vector<std::string> studies = data.studies();
  if (std::find(studies.begin(), studies.end(), study) == studies.end()) {
    throw ReportError(fmt::format("study '{}' is not in the database (studies: {})", study,
                                  studies.empty() ? std::string("none") : fmt::format("{}", fmt::join(studies, ", "))));
  }
  db::Connection& db = data.connection();
  const std::string q = sql_quote(study);
  std::map<std::int64_t, std::string> axes;
  // The axes of each cell's first point (its seeds share them).
  for (const auto& v :
       db::run_query(db, fmt::format("SELECT cell, axis, value FROM point_axes WHERE study = {0} AND "
                                     "point IN (SELECT min(idx) FROM points WHERE study = {0} "
                                     "GROUP BY cell) ORDER BY cell",
                                     q))
           .rows) {
    const std::string axis = value_text(v[1]);
    if (map_coordinate_axis(axis) || axis.find("seed") != std::string::npos) continue;
    std::string& t = axes[value_int(v[0])];
    t += (t.empty() ? "" : ", ") + axis_label(axis, value_text(v[2]));
  }
  Side s;
  for (const auto& v :
       db::run_query(db, fmt::format("SELECT cell, prefracture, theta_deg, sigma_Hmax_MPa, "
                                     "sigma_hmin_MPa, dsigma_MPa, alpha, beta, runs, n_classified, "
                                     "majority, agreement FROM interaction_cells WHERE study = {} "
                                     "ORDER BY cell, prefracture",
                                     q))
           .rows) {
    CellChange c;
    c.prefracture = value_int(v[1]);
    c.theta_deg = value_double(v[2]);
    c.sigma_H_MPa = value_double(v[3]);
    c.sigma_h_MPa = value_double(v[4]);
    c.dsigma_MPa = value_double(v[5]);
    c.alpha = value_double(v[6]);
    c.beta = value_double(v[7]);
    c.a.runs = value_int(v[8]);
    c.a.classified = value_int(v[9]);
    c.a.cls = value_text(v[10]);
    if (c.a.cls.empty() && c.a.classified > 0) c.a.cls = "tie";
    c.a.agreement = value_double(v[11]);
    c.axes = axes[value_int(v[0])];
    s.keys.push_back(fmt::format("{:.9g}|{:.9g}|{:.9g}|{:.9g}|{:.9g}|{}|{}", c.theta_deg,
                                 c.sigma_H_MPa, c.sigma_h_MPa, c.alpha, c.beta, c.prefracture,
                                 c.axes));
    s.cells.push_back(std::move(c));
  }
  return s;
}

constexpr Rgb kTieGrey{150, 150, 150};

Rgb class_colour(const std::string& cls) {
  if (cls == "tie" || cls.empty()) return kTieGrey;
  MapRow probe;
  probe.cls = cls;
  return cell_style(probe).colour;
}

// A half disc: left (A) or right (B).
void half_disc(Drawing& d, double x, double y, double r, bool left, Rgb colour, bool empty) {
  std::vector<std::pair<double, double>> pts;
  const double from = left ? 0.5 * std::numbers::pi : -0.5 * std::numbers::pi;
  for (int i = 0; i <= 16; ++i) {
    const double a = from + std::numbers::pi * i / 16.0;
    pts.emplace_back(x + r * std::cos(a), y + r * std::sin(a));
  }
  Style s = empty ? stroke_style(colour, 1.0, {2.0, 2.0}) : fill_style(colour, kBlack, 0.8);
  d.polyline(std::move(pts), true, s);
}

}  // namespace

std::size_t Comparison::changed() const {
  return static_cast<std::size_t>(
      std::count_if(cells.begin(), cells.end(), [](const CellChange& c) { return c.changed(); }));
}

std::size_t Comparison::compared() const {
  return static_cast<std::size_t>(std::count_if(cells.begin(), cells.end(), [](const CellChange& c) {
    return !c.a.cls.empty() && !c.b.cls.empty();
  }));
}

Comparison compare_studies(ReportData& data, const std::string& a, const std::string& b) {
  Comparison out;
  out.a = a;
  out.b = b;
  Side sa = read_side(data, a), sb = read_side(data, b);
  std::map<std::string, std::size_t> in_b;
  for (std::size_t i = 0; i < sb.keys.size(); ++i) in_b.emplace(sb.keys[i], i);
  std::set<std::size_t> matched;
  for (std::size_t i = 0; i < sa.cells.size(); ++i) {
    auto it = in_b.find(sa.keys[i]);
    if (it == in_b.end()) {
      ++out.only_a;
      continue;
    }
    CellChange c = sa.cells[i];
    c.b = sb.cells[it->second].a;
    matched.insert(it->second);
    out.cells.push_back(std::move(c));
  }
  out.only_b = sb.cells.size() - matched.size();
  return out;
}

Drawing difference_figure(const Comparison& c) {
  const double left = 72, top = 44, pw = 500, ph = 380;
  Drawing d(left + pw + 260, top + ph + 60);
  double xmin = 0.0, xmax = 90.0, ymax = 1.0;
  for (const auto& cell : c.cells) {
    xmin = std::min(xmin, cell.theta_deg);
    xmax = std::max(xmax, cell.theta_deg);
    ymax = std::max(ymax, cell.dsigma_MPa);
  }
  ymax *= 1.25;
  double ylo = 0.0;
  nice_range(ylo, ymax, 6);
  Axes ax = Axes::make(left, top, pw, ph, xmin - 3.0, xmax + 4.0, 0.0, ymax);
  draw_axes(d, ax, "approach angle θ (deg)", "Δσ = σH − σh (MPa)",
            fmt::format("{} → {}: {} of {} cells changed class", c.a, c.b, c.changed(), c.compared()));
  std::map<std::pair<long, long>, int> at, seen;
  auto key = [](const CellChange& k) {
    return std::pair{std::lround(k.theta_deg * 1e3), std::lround(k.dsigma_MPa * 1e3)};
  };
  for (const auto& cell : c.cells) ++at[key(cell)];
  for (const auto& cell : c.cells) {
    const int n = at[key(cell)], k = seen[key(cell)]++;
    const double x = ax.x(cell.theta_deg) + (k - 0.5 * (n - 1)) * 20.0, y = ax.y(cell.dsigma_MPa);
    const std::string a = cell.a.cls.empty() ? "none" : cell.a.cls;
    const std::string b = cell.b.cls.empty() ? "none" : cell.b.cls;
    d.begin_group({"diff-cell",
                   {{"a", a}, {"b", b}, {"changed", cell.changed() ? "1" : "0"}},
                   fmt::format("θ = {:g}°, σH = {:g} MPa, σh = {:g} MPa, α = {:g}, β = {:g}{}{}: "
                               "{} {} ({} runs) → {} {} ({} runs)",
                               cell.theta_deg, cell.sigma_H_MPa, cell.sigma_h_MPa, cell.alpha,
                               cell.beta, cell.axes.empty() ? "" : ", ", cell.axes, c.a, a,
                               cell.a.runs, c.b, b, cell.b.runs)});
    half_disc(d, x, y, 8.0, true, class_colour(cell.a.cls), cell.a.cls.empty());
    half_disc(d, x, y, 8.0, false, class_colour(cell.b.cls), cell.b.cls.empty());
    if (cell.changed()) d.circle(x, y, 11.5, stroke_style(kBlack, 2.0));
    d.end_group();
  }
  double lx = left + pw + 24, ly = top + 6;
  d.text(Text{lx, ly, "majority class", 13, Anchor::start, 0.0, true, kBlack});
  ly += 20;
  for (const char* k : {"cross", "dilate", "arrest", "undecided", "not_reached", "tie"}) {
    d.rect(lx + 2, ly - 10, 12, 12, fill_style(class_colour(k), kBlack, 0.8));
    d.text(lx + 22, ly, std::string(k) == "not_reached" ? "not reached" : k, 12);
    ly += 20;
  }
  ly += 6;
  d.text(lx, ly, fmt::format("left half: {}", c.a), 11);
  ly += 15;
  d.text(lx, ly, fmt::format("right half: {}", c.b), 11);
  ly += 15;
  d.text(lx, ly, "ring: the class changed", 11);
  ly += 15;
  d.text(lx, ly, "dashed: no class yet", 11);
  return d;
}

}  // namespace fracmap::report
