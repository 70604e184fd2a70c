#include "report/drawing.h"

#include <cairo.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace fracmap::report {

namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

std::string hex(Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

std::string num(double v) {
  if (!std::isfinite(v)) return "0";
  std::string s = fmt::format("{:.2f}", v);
  // Trim trailing zeros: "12.50" -> "12.5", "3.00" -> "3".
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string style_attrs(const Style& s) {
  std::string out;
  if (s.fill) {
    out += fmt::format(" fill=\"{}\"", hex(s.fill_colour));
    if (s.opacity < 1.0) out += fmt::format(" fill-opacity=\"{}\"", num(s.opacity));
  } else {
    out += " fill=\"none\"";
  }
  if (s.stroke) {
    out += fmt::format(" stroke=\"{}\" stroke-width=\"{}\"", hex(s.stroke_colour),
                       num(s.stroke_width));
    if (!s.dash.empty()) {
      std::string d;
      for (double v : s.dash) {
        if (!d.empty()) d += ',';
        d += num(v);
      }
      out += fmt::format(" stroke-dasharray=\"{}\"", d);
    }
  } else {
    out += " stroke=\"none\"";
  }
  return out;
}

const char* anchor_name(Anchor a) {
  switch (a) {
    case Anchor::start: return "start";
    case Anchor::middle: return "middle";
    case Anchor::end: return "end";
  }
  return "start";
}

struct SvgWriter {
  std::string& out;
  void operator()(const Line& l) const {
    out += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"{}/>\n", num(l.x1), num(l.y1),
                       num(l.x2), num(l.y2), style_attrs(l.style));
  }
  void operator()(const Polyline& p) const {
    std::string pts;
    for (const auto& [x, y] : p.points) {
      if (!pts.empty()) pts += ' ';
      pts += num(x);
      pts += ',';
      pts += num(y);
    }
    out += fmt::format("<{} points=\"{}\"{}/>\n", p.closed ? "polygon" : "polyline", pts,
                       style_attrs(p.style));
  }
  void operator()(const Circle& c) const {
    out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}/>\n", num(c.cx), num(c.cy),
                       num(c.r), style_attrs(c.style));
  }
  void operator()(const Rect& r) const {
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"{}/>\n", num(r.x),
                       num(r.y), num(r.w), num(r.h), style_attrs(r.style));
  }
  void operator()(const Text& t) const {
    std::string transform;
    if (t.rotate_deg != 0.0) {
      transform = fmt::format(" transform=\"rotate({} {} {})\"", num(-t.rotate_deg), num(t.x),
                              num(t.y));
    }
    out += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{}\"{}{}>{}</text>\n",
        num(t.x), num(t.y), num(t.size), anchor_name(t.anchor), hex(t.colour),
        t.bold ? " font-weight=\"bold\"" : "", transform, xml_escape(t.text));
  }
  void operator()(const GroupBegin& g) const {
    out += "<g";
    if (!g.css_class.empty()) out += fmt::format(" class=\"{}\"", xml_escape(g.css_class));
    for (const auto& [k, v] : g.data) out += fmt::format(" data-{}=\"{}\"", k, xml_escape(v));
    out += ">";
    if (!g.title.empty()) out += fmt::format("<title>{}</title>", xml_escape(g.title));
    out += "\n";
  }
  void operator()(const GroupEnd&) const { out += "</g>\n"; }
};

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

// Fills then strokes the current path according to s.
void paint(cairo_t* cr, const Style& s) {
  if (s.fill) {
    set_colour(cr, s.fill_colour, s.opacity);
    if (s.stroke) {
      cairo_fill_preserve(cr);
    } else {
      cairo_fill(cr);
    }
  }
  if (s.stroke) {
    set_colour(cr, s.stroke_colour);
    cairo_set_line_width(cr, s.stroke_width);
    if (s.dash.empty()) {
      cairo_set_dash(cr, nullptr, 0, 0.0);
    } else {
      cairo_set_dash(cr, s.dash.data(), static_cast<int>(s.dash.size()), 0.0);
    }
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
}

struct CairoWriter {
  cairo_t* cr;
  void operator()(const Line& l) const {
    cairo_move_to(cr, l.x1, l.y1);
    cairo_line_to(cr, l.x2, l.y2);
    Style s = l.style;
    s.fill = false;
    paint(cr, s);
  }
  void operator()(const Polyline& p) const {
    if (p.points.empty()) return;
    cairo_move_to(cr, p.points[0].first, p.points[0].second);
    for (std::size_t i = 1; i < p.points.size(); ++i) {
      cairo_line_to(cr, p.points[i].first, p.points[i].second);
    }
    if (p.closed) cairo_close_path(cr);
    paint(cr, p.style);
  }
  void operator()(const Circle& c) const {
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.cx, c.cy, c.r, 0.0, 2.0 * std::numbers::pi);
    paint(cr, c.style);
  }
  void operator()(const Rect& r) const {
    cairo_rectangle(cr, r.x, r.y, r.w, r.h);
    paint(cr, r.style);
  }
  void operator()(const Text& t) const {
    cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                           t.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, t.size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, t.text.c_str(), &ext);
    double dx = 0.0;
    if (t.anchor == Anchor::middle) dx = -0.5 * ext.x_advance;
    if (t.anchor == Anchor::end) dx = -ext.x_advance;
    cairo_save(cr);
    cairo_translate(cr, t.x, t.y);
    if (t.rotate_deg != 0.0) cairo_rotate(cr, -t.rotate_deg * std::numbers::pi / 180.0);
    cairo_move_to(cr, dx, 0.0);
    set_colour(cr, t.colour);
    cairo_show_text(cr, t.text.c_str());
    cairo_new_path(cr);
    cairo_restore(cr);
  }
  void operator()(const GroupBegin&) const {}
  void operator()(const GroupEnd&) const {}
};

}  // namespace

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string to_svg(const Drawing& d, const std::string& id, const std::string& aria_label) {
  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" role=\"img\" aria-label=\"{}\" "
      "width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" font-family=\"{}, Verdana, sans-serif\">\n",
      xml_escape(id), xml_escape(aria_label), num(d.width()), num(d.height()), num(d.width()),
      num(d.height()), kFontFamily);
  out += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n",
                     num(d.width()), num(d.height()));
  SvgWriter w{out};
  for (const Item& item : d.items()) std::visit(w, item);
  out += "</svg>\n";
  return out;
}

void write_png(const Drawing& d, const std::string& path, double scale) {
  const int w = static_cast<int>(std::ceil(d.width() * scale));
  const int h = static_cast<int>(std::ceil(d.height() * scale));
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("cairo: cannot create a {}x{} image", w, h));
  }
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                         &cairo_destroy);
  cairo_scale(cr.get(), scale, scale);
  cairo_set_source_rgb(cr.get(), 1.0, 1.0, 1.0);
  cairo_paint(cr.get());
  cairo_set_line_join(cr.get(), CAIRO_LINE_JOIN_ROUND);
  CairoWriter writer{cr.get()};
  for (const Item& item : d.items()) std::visit(writer, item);
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        fmt::format("cairo: drawing failed: {}", cairo_status_to_string(cairo_status(cr.get()))));
  }
  cairo_surface_flush(surface.get());
  cairo_status_t st = cairo_surface_write_to_png(surface.get(), path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", path, cairo_status_to_string(st)));
  }
}

}  // namespace fracmap::report
