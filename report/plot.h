#pragma once
// Axes, ticks, markers and colour ramps on top of Drawing.
#include <string>
#include <vector>

#include "report/drawing.h"

namespace fracmap::report {

// A linear map from a data range onto a pixel range.
struct Scale {
  double d0 = 0.0, d1 = 1.0;  // data
  double p0 = 0.0, p1 = 1.0;  // pixels
  double operator()(double v) const {
    return d1 == d0 ? 0.5 * (p0 + p1) : p0 + (v - d0) * (p1 - p0) / (d1 - d0);
  }
};

// "Nice" tick values covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// The range widened to the outer nice ticks.
void nice_range(double& lo, double& hi, int target = 6);
// Tick label without needless digits.
std::string tick_label(double v, double step);

// A plot panel: frame, ticks, tick labels, axis labels with units, title.
struct Axes {
  double left, top, width, height;  // the plot area in pixels
  Scale x, y;                       // y: p0 is the bottom edge
  static Axes make(double left, double top, double width, double height, double x0, double x1,
                   double y0, double y1);
  bool inside(double px, double py) const {
    return px >= left - 0.5 && px <= left + width + 0.5 && py >= top - 0.5 &&
           py <= top + height + 0.5;
  }
};
void draw_axes(Drawing& d, const Axes& a, const std::string& xlabel, const std::string& ylabel,
               const std::string& title, bool grid = true, int xticks = 6, int yticks = 6);

// Marker shapes that read in greyscale by shape and fill alone.
enum class Marker { circle, square, triangle, diamond, x_mark, ring_dashed, plus, triangle_down };
void draw_marker(Drawing& d, Marker m, double x, double y, double size, Rgb colour, bool filled);

// Sequential ramp with monotonic lightness (viridis), t in [0, 1].
Rgb viridis(double t);
// A vertical colour bar with labelled ends.
void draw_colour_bar(Drawing& d, double x, double y, double w, double h, double v0, double v1,
                     const std::string& label);

Style stroke_style(Rgb c, double width = 1.0, std::vector<double> dash = {});
Style fill_style(Rgb fill, Rgb stroke = kBlack, double width = 1.0);

}  // namespace fracmap::report
