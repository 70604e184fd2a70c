#pragma once
// A figure is drawn once into a Drawing (a display list in pixel units, y
// down), then rendered twice: as SVG text for the HTML page and as a PNG
// through cairo. The SVG keeps text as text and carries data attributes on
// groups (the tests count map symbols by them), which cairo's own SVG
// surface would turn into glyph outlines without attributes.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace fracmap::report {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};

struct Style {
  bool stroke = true;
  Rgb stroke_colour = kBlack;
  double stroke_width = 1.0;
  std::vector<double> dash;  // empty: solid
  bool fill = false;
  Rgb fill_colour = kWhite;
  double opacity = 1.0;      // fill opacity
};

enum class Anchor : std::uint8_t { start, middle, end };

struct Line {
  double x1, y1, x2, y2;
  Style style;
};
struct Polyline {
  std::vector<std::pair<double, double>> points;
  bool closed = false;
  Style style;
};
struct Circle {
  double cx, cy, r;
  Style style;
};
struct Rect {
  double x, y, w, h;
  Style style;
};
struct Text {
  double x, y;  // baseline point
  std::string text;  // UTF-8
  double size = 12.0;
  Anchor anchor = Anchor::start;
  double rotate_deg = 0.0;  // about (x, y), counter-clockwise positive on screen
  bool bold = false;
  Rgb colour = kBlack;
};
// Opens a group: SVG <g> with a class and data-* attributes and an optional
// <title> tooltip; ignored by the PNG renderer.
struct GroupBegin {
  std::string css_class;
  std::vector<std::pair<std::string, std::string>> data;  // data-NAME="value"
  std::string title;
};
struct GroupEnd {};

using Item = std::variant<Line, Polyline, Circle, Rect, Text, GroupBegin, GroupEnd>;

class Drawing {
 public:
  Drawing(double width, double height) : width_(width), height_(height) {}
  double width() const { return width_; }
  double height() const { return height_; }
  const std::vector<Item>& items() const { return items_; }

  void line(double x1, double y1, double x2, double y2, const Style& s) {
    items_.emplace_back(Line{x1, y1, x2, y2, s});
  }
  void polyline(std::vector<std::pair<double, double>> pts, bool closed, const Style& s) {
    items_.emplace_back(Polyline{std::move(pts), closed, s});
  }
  void circle(double cx, double cy, double r, const Style& s) {
    items_.emplace_back(Circle{cx, cy, r, s});
  }
  void rect(double x, double y, double w, double h, const Style& s) {
    items_.emplace_back(Rect{x, y, w, h, s});
  }
  void text(Text t) { items_.emplace_back(std::move(t)); }
  void text(double x, double y, std::string s, double size = 12.0, Anchor a = Anchor::start) {
    items_.emplace_back(Text{x, y, std::move(s), size, a, 0.0, false, kBlack});
  }
  void begin_group(GroupBegin g) { items_.emplace_back(std::move(g)); }
  void end_group() { items_.emplace_back(GroupEnd{}); }

 private:
  double width_, height_;
  std::vector<Item> items_;
};

// SVG element (no XML declaration) for inlining into XHTML. id: the svg id.
std::string to_svg(const Drawing& d, const std::string& id, const std::string& aria_label);
// Writes a PNG at `scale` pixels per drawing unit. Throws std::runtime_error.
void write_png(const Drawing& d, const std::string& path, double scale = 2.0);

// XML text escaping (&, <, >, ", ').
std::string xml_escape(std::string_view s);

}  // namespace fracmap::report
