#include "report/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "report/compare.h"
#include "report/data.h"
#include "report/drawing.h"
#include "report/figures.h"
#include "studies/field_reference.h"

namespace fracmap::report {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCss = R"css(
body { font-family: "DejaVu Sans", Verdana, sans-serif; color: #111; background: #fff;
       margin: 1.5em auto; max-width: 1360px; padding: 0 1em; line-height: 1.4; }
p, figcaption, summary, li { overflow-wrap: break-word; }
h1 { font-size: 1.6em; } h2 { font-size: 1.35em; border-bottom: 2px solid #444; margin-top: 2em; }
h3 { font-size: 1.15em; margin-top: 1.6em; } h4 { font-size: 1.02em; margin-top: 1.2em; }
figure { margin: 1em 0; } figcaption { font-size: 0.9em; color: #333; max-width: 900px; }
svg { max-width: 100%; height: auto; display: block; }
table { border-collapse: collapse; font-size: 0.82em; margin: 0.5em 0 1em 0; }
th, td { border: 1px solid #bbb; padding: 2px 6px; text-align: right; vertical-align: top; }
th { background: #eee; } td.t { text-align: left; }
.scroll { overflow-x: auto; max-width: 100%; }
.run-figures { display: grid; gap: 0.6em 1.2em; align-items: start;
               grid-template-columns: repeat(auto-fill, minmax(min(100%, 380px), 1fr)); }
.run-figures figure { margin: 0.4em 0; min-width: 0; }
.run-figures figcaption { font-size: 0.84em; }
details { margin: 0.6em 0; border: 1px solid #ccc; padding: 0.3em 0.8em; }
summary { cursor: pointer; font-weight: bold; }
code { font-size: 0.95em; }
@media print { details { border: none; } .scroll { overflow: visible; } }
)css";

std::string esc(std::string_view s) { return xml_escape(s); }

std::string slug(std::string_view s) {
  std::string out;
  for (char c : s) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out.empty() ? "_" : out;
}

std::string cell(const std::string& text, bool is_text) {
  return fmt::format("<td{}>{}</td>", is_text ? " class=\"t\"" : "", esc(text));
}

std::string run_link(const std::string& run_id) {
  return fmt::format("<td class=\"t\"><a href=\"#run-{}\"><code>{}</code></a></td>", slug(run_id),
                     esc(run_id));
}

// Three significant digits, fixed notation where that reads (1e-3 to 1e6),
// "—" for a missing value.
std::string sig(double v) {
  if (!std::isfinite(v)) return "—";
  if (v == 0.0) return "0";
  const double a = std::fabs(v);
  if (a < 1e-3 || a >= 1e6) return fmt::format("{:.2e}", v);
  const int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(a))));
  return fmt::format("{:.{}f}", v, decimals);
}

// The tables' engineering units: mm and mL per metre of thickness for a
// laboratory block, m and m³/m for a field slice (a metre or more across,
// as the figures' axes switch).
struct Units {
  bool field = false;
  std::string length() const { return field ? "m" : "mm"; }
  double len(double m) const { return field ? m : 1e3 * m; }
  std::string volume() const { return field ? "m³/m" : "mL/m"; }
  double vol(double m3) const { return field ? m3 : 1e6 * m3; }
};

Units units_of(const std::vector<RunInfo>& runs) {
  Units u;
  for (const auto& r : runs) u.field = u.field || r.scene.width >= 1.0;
  return u;
}

// ", injected time: the mechanical time × numerics.time_scale = 3000
// (docs/decisions/0009)" for the scales of the study's runs.
std::string time_scale_note(const std::vector<RunInfo>& runs) {
  std::set<double> scales;
  for (const auto& r : runs) scales.insert(r.scene.time_scale);
  if (scales.empty() || (scales.size() == 1 && *scales.begin() == 1.0)) return {};
  std::string list;
  for (double s : scales) list += fmt::format("{}{:g}", list.empty() ? "" : " or ", s);
  return fmt::format(" (injected time: the model's mechanical time × numerics.time_scale = {}, "
                     "docs/decisions/0009)",
                     list);
}

// One metrics_json member as a table row shows it: the name without its
// unit suffix, the value in the tables' units, the unit.
struct Quantity {
  std::string name, value, unit;
  bool numeric = false;
};

Quantity quantity(const std::string& key, const std::string& value, const Units& u) {
  Quantity q;
  // The unit suffixes of outcome_metrics_json (studies/run_record.cpp), SI.
  struct Suffix {
    std::string_view suffix;
    double factor;
    std::string unit;
  };
  const Suffix suffixes[] = {{"_Pa", 1e-6, "MPa"},
                             {"_m3", u.vol(1.0), u.volume()},
                             {"_m", u.len(1.0), u.length()},
                             {"_s", 1.0, "s"}};
  std::string base = key;
  double factor = 1.0;
  q.unit = "-";
  bool matched = false;
  for (const Suffix& x : suffixes) {
    if (key.size() > x.suffix.size() && key.ends_with(x.suffix)) {
      base.resize(key.size() - x.suffix.size());
      factor = x.factor;
      q.unit = x.unit;
      matched = true;
      break;
    }
  }
  if (!matched && key.find("fraction") != std::string::npos) {
    factor = 100.0;
    q.unit = "%";
  }
  std::replace(base.begin(), base.end(), '_', ' ');
  q.name = base;
  if (value.empty()) {
    q.value = "—";
    q.numeric = true;  // a number's column, without the number
  } else if (value == "true" || value == "false") {
    q.value = value == "true" ? "yes" : "no";
    q.unit = "-";
  } else {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    q.numeric = end != value.c_str() && *end == '\0';
    const bool integer = q.numeric && value.find_first_of(".eE") == std::string::npos;
    if (!q.numeric) {
      q.value = value;
      q.unit = "-";
    } else {
      q.value = integer && factor == 1.0 ? value : sig(v * factor);
    }
  }
  return q;
}

// The provenance table's columns in words and units.
std::string provenance_header(const std::string& column) {
  static const std::map<std::string, std::string> names = {
      {"run_id", "run"}, {"wall_s", "wall (s)"}, {"simulated_time_s", "simulated time (s, mechanical)"},
      {"model_version", "model"}, {"git_commit", "commit"}, {"peak_memory_bytes", "peak memory (MiB)"},
      {"created_utc", "created (UTC)"}, {"started_utc", "started (UTC)"}, {"finished_utc", "finished (UTC)"}};
  auto it = names.find(column);
  return it == names.end() ? column : it->second;
}

bool provenance_numeric(const std::string& column) {
  for (const char* c : {"attempts", "wall_s", "simulated_time_s", "steps", "particles", "threads",
                        "peak_memory_bytes"}) {
    if (column == c) return true;
  }
  return false;
}

// "2026-12-21T16:44:16.716Z" -> "2026-12-21 16:44:16" (the header says UTC).
std::string utc_text(const std::string& value) {
  if (value.size() < 19 || value[10] != 'T') return value;
  std::string out = value.substr(0, 19);
  out[10] = ' ';
  return out;
}

std::string provenance_value(const std::string& column, const std::string& value) {
  if (value.empty()) return "—";
  if (column.ends_with("_utc")) return utc_text(value);
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0') return value;
  if (column == "wall_s") return fmt::format("{:.1f}", v);
  if (column == "simulated_time_s") return sig(v);
  if (column == "peak_memory_bytes") return fmt::format("{:.0f}", v / (1024.0 * 1024.0));
  return value;
}

class Builder {
 public:
  Builder(const ReportOptions& o, fs::path out) : opt_(o), out_(std::move(out)) {}

  std::string html;
  ReportSummary summary;

  // Inline SVG plus a PNG beside the page; returns the figure element.
  std::string figure(const Drawing& d, const std::string& file_stem, const std::string& label,
                     const std::string& caption) {
    std::string png = fmt::format("figures/{}.png", file_stem);
    if (written_.insert(png).second) {
      write_png(d, (out_ / png).string(), opt_.png_scale);
      ++summary.figures;
    }
    std::string id = fmt::format("fig-{}", ++figure_count_);
    return fmt::format("<figure id=\"{}\">\n{}<figcaption>{} <a href=\"{}\">PNG</a></figcaption>\n"
                       "</figure>\n",
                       id, to_svg(d, fmt::format("{}-svg", id), label), caption, esc(png));
  }

 private:
  const ReportOptions& opt_;
  fs::path out_;
  std::set<std::string> written_;
  int figure_count_ = 0;
};

std::string status_line(const std::vector<RunInfo>& runs) {
  std::map<std::string, int> counts;
  for (const auto& r : runs) ++counts[r.status];
  std::string out;
  for (const auto& [k, n] : counts) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", n, k);
  return out.empty() ? "no runs" : out;
}

std::string fixed(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("—");
}

std::string axes_text(const std::vector<std::pair<std::string, std::string>>& axes) {
  std::string out;
  for (const auto& [k, v] : axes) out += (out.empty() ? "" : ", ") + axis_label(k, v);
  return out;
}

std::string b_text(const FieldRow& f) {
  if (!std::isfinite(f.b_value)) {
    return fmt::format("— ({} events above Mc, 50 needed)", f.b_events);
  }
  return fmt::format("{:.2f} ± {:.2f} (Mc {:.1f}, {} events)", f.b_value, f.b_sigma, f.b_mc, f.b_events);
}

// The field section of a study whose scene is a field preset (issue 21): the
// stored field figures per run, the model against the recorded figures
// (studies/records/), and the reference's Fig. 12-14 kind of figures for the
// run with the most events.
void field_section(Builder& b, ReportData& data, const std::string& study, const std::vector<RunInfo>& runs) {
  // The preset the study starts from: its `scene` when that is a preset (or
  // the `preset` of a scene file run as a study), else the `preset` of the
  // scene file its `scene` names, as stored at registration (schema 8).
  std::string preset = study::scene_preset_of(data.study_text(study));
  const std::string scene_file = preset.empty() ? data.scene_text(study) : std::string();
  if (preset.empty()) preset = study::scene_preset_of(scene_file);
  const std::string sid = slug(study);
  std::string& h = b.html;
  if (!study::is_field_preset(preset)) {
    // A scene file registered before schema 8 is not in the database: say so
    // where the runs are field slices with field figures, rather than pass
    // over them silently.
    const bool field_scale =
        !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const RunInfo& r) { return r.scene.width >= 1.0; });
    if (preset.empty() && scene_file.empty() && field_scale && study::names_scene_file(data.study_text(study)) &&
        !data.field_rows(study).empty()) {
      h += fmt::format("<h3 id=\"field-{}\">Field figures</h3>\n", sid);
      h += "<p>This study's scene is a scene file that was registered before schema version 8, so the "
           "database does not hold it and the preset it starts from is unknown: run the study once more "
           "with this fracmap (done runs are not run again) to store it and have the field section.</p>\n";
    }
    return;
  }
  h += fmt::format("<h3 id=\"field-{}\">Field figures</h3>\n", sid);
  const std::vector<FieldRow> rows = data.field_rows(study);
  if (rows.empty()) {
    h += "<p>No field figures are stored for this study's runs (none done yet, or done before schema "
         "version 7): run the study again with this fracmap to have them.</p>\n";
    return;
  }
  h += fmt::format(
      "<p>The scene <code>{}</code> is a field slice: each done run's field figures as the table "
      "<code>field_results</code> stores them (view <code>field_runs</code>; docs/decisions/0026). "
      "Events count every clustered event; magnitudes come from M0 per metre of thickness (2D). "
      "Leaked through the fault: the fluid the fault band's pores and those past it gained over "
      "the injection, m³ per metre at zero pressure.</p>\n",
      esc(preset));
  h += "<div class=\"scroll\"><table class=\"field-runs\">\n<tr>";
  for (const char* c : {"point", "axes", "seed", "fidelity", "events", "shear", "explosive", "implosive",
                        "shear share (%)", "Mw min", "Mw max", "b-value", "max pressure (MPa)",
                        "injected (m³/m)", "fault class", "half-length, cracks (m)", "half-length, events (m)",
                        "half-length, fluid-filled (m)", "events beyond the fault", "leaked (m³/m)",
                        "leaked (% of injected)", "wall (s)", "run"}) {
    h += fmt::format("<th>{}</th>", esc(c));
  }
  h += "</tr>\n";
  for (const FieldRow& f : rows) {
    h += "<tr>" + cell(std::to_string(f.point), false) + cell(axes_text(f.axes), true) +
         cell(std::to_string(f.seed), false) + cell(f.fidelity, true) + cell(std::to_string(f.events), false) +
         cell(std::to_string(f.shear), false) + cell(std::to_string(f.explosive), false) +
         cell(std::to_string(f.implosive), false) + cell(fixed(100.0 * f.shear_share, 1), false) +
         cell(fixed(f.mw_min, 2), false) + cell(fixed(f.mw_max, 2), false) + cell(b_text(f), true) +
         cell(fixed(f.max_pressure_Pa / 1e6, 2), false) + cell(fmt::format("{:.4g}", f.injected_volume_m3), false) +
         cell(f.fault_class, true) + cell(fixed(f.half_length_cracks_m, 1), false) +
         cell(fixed(f.half_length_events_m, 1), false) + cell(fixed(f.half_length_fluid_m, 1), false) +
         cell(std::to_string(f.events_beyond_fault), false) + cell(fmt::format("{:.4g}", f.leaked_fluid_m3), false) +
         cell(fixed(100.0 * f.leaked_share, 1), false) + cell(fixed(f.wall_s, 1), false) + run_link(f.run_id) +
         "</tr>\n";
  }
  h += "</table></div>\n";

  // The model against the record.
  const study::FieldReference* rec = study::find_field_reference(preset);
  if (rec == nullptr) {
    h += fmt::format("<p>No recorded figures are kept for <code>{}</code> (studies/records/).</p>\n", esc(preset));
  } else {
    h += fmt::format("<h4>Model against the record</h4>\n<p>Record: {} (<code>{}</code>){}.</p>\n",
                     esc(rec->reference), esc(rec->file), rec->note.empty() ? "" : "; " + esc(rec->note));
    h += "<div class=\"scroll\"><table class=\"field-record\">\n<tr><th>figure</th><th>unit</th><th>record</th>";
    for (const FieldRow& f : rows) {
      const std::string a = axes_text(f.axes);
      h += fmt::format("<th>model, point {}{}</th>", f.point, a.empty() ? "" : " (" + esc(a) + ")");
    }
    h += "</tr>\n";
    const std::string not_reported = "not reported";
    auto row = [&](const std::string& figure, const std::string& unit, const std::string& record, auto model) {
      h += "<tr>" + cell(figure, true) + cell(unit, true) + cell(record, true);
      for (const FieldRow& f : rows) h += cell(model(f), false);
      h += "</tr>\n";
    };
    row("located events", "-",
        fmt::format("{} ({} upper layer, {} lower)", rec->events_located, rec->events_upper_layer,
                    rec->events_lower_layer),
        [](const FieldRow& f) { return fmt::format("{} with a magnitude ({} clustered)", f.events_with_mw, f.events); });
    row("shear / explosive / implosive events", "-", not_reported,
        [](const FieldRow& f) { return fmt::format("{} / {} / {}", f.shear, f.explosive, f.implosive); });
    row("shear share", "%", not_reported, [](const FieldRow& f) { return fixed(100.0 * f.shear_share, 1); });
    row("Mw, smallest", "-", fmt::format("{:.2f}", rec->mw_min), [](const FieldRow& f) { return fixed(f.mw_min, 2); });
    row("Mw, largest", "-", fmt::format("{:.2f}", rec->mw_max), [](const FieldRow& f) { return fixed(f.mw_max, 2); });
    row("Gutenberg-Richter b-value", "-", not_reported, [](const FieldRow& f) { return b_text(f); });
    row("pressure, maximum", "MPa", fmt::format("below {:g} (treating pressure)", rec->treating_pressure_max_Pa / 1e6),
        [](const FieldRow& f) { return fmt::format("{:.2f} (borehole, effective)", f.max_pressure_Pa / 1e6); });
    row("injection time", "h", fmt::format("{:g}", rec->injection_s / 3600.0),
        [](const FieldRow& f) { return fixed(f.injected_time_s / 3600.0, 2); });
    row("fault class", "-", not_reported, [](const FieldRow& f) { return f.fault_class; });
    row("leaked through the fault", "m³/m (% of injected)", rec->fault_leakage.empty() ? not_reported : rec->fault_leakage,
        [](const FieldRow& f) { return fmt::format("{:.4g} ({:.1f} %)", f.leaked_fluid_m3, 100.0 * f.leaked_share); });
    row("half-length: cracks / events / fluid-filled", "m", not_reported, [](const FieldRow& f) {
      return fmt::format("{:.1f} / {:.1f} / {:.1f}", f.half_length_cracks_m, f.half_length_events_m,
                         f.half_length_fluid_m);
    });
    row("events beyond the fault", "-", not_reported,
        [](const FieldRow& f) { return std::to_string(f.events_beyond_fault); });
    h += "</table></div>\n<p>Read with care: the model is a 2D slice (moments and fluid volumes per metre "
         "of thickness) against a 3D record, so event counts and magnitudes compare in range and "
         "order, not one for one; the scene's stresses are effective (PHYSICS.md 5), so its pressures "
         "are above the reservoir's initial pore pressure, while the record's is the treating pressure "
         "as reported.</p>\n";
  }

  // Figures of the run with the most events (the first in point order on a tie).
  const FieldRow* shown = &rows.front();
  for (const FieldRow& f : rows) {
    if (f.events_with_mw > shown->events_with_mw) shown = &f;
  }
  auto info = std::find_if(runs.begin(), runs.end(), [&](const RunInfo& r) { return r.run_id == shown->run_id; });
  if (info == runs.end()) return;
  const std::string a = axes_text(shown->axes);
  h += fmt::format("<h4>Run of point {}{}: its events</h4>\n", shown->point, a.empty() ? "" : " (" + esc(a) + ")");
  const RunDetail d = data.detail(shown->run_id);
  const std::string stem = fmt::format("{}-field-{}", sid, slug(shown->run_id));
  int drawn = 0;
  auto add = [&](const std::optional<Drawing>& fig, const char* what, const std::string& label,
                 const std::string& caption) {
    if (!fig) return;
    ++drawn;
    h += b.figure(*fig, fmt::format("{}-{}", stem, what), label, caption);
  };
  add(field_events_figure(*info, d, shown->injection_start_s), "events",
      fmt::format("Field events over cracks and pressure, point {}", shown->point),
      fmt::format("The reference's Fig. 12 kind: {} events at their centroids (square shear, circle "
                  "explosive, triangle implosive; size by Mw) over the cracks (faint) and the fluid "
                  "pressure of the latest stored state (area ∝ p); the fault's band dashed, the borehole "
                  "white; framed on the injection's cracks, the events and the fault.",
                  d.events.size()));
  add(field_sources_figure(*info, d, shown->injection_start_s), "sources",
      fmt::format("Shear and tensile events with their moment tensors, point {}", shown->point),
      "The reference's Fig. 13 kind: each event's moment-tensor principal axes at its centroid, "
      "tension (T) as outward arrows, compression (P) as inward dashed ones, length ∝ |eigenvalue|, "
      "coloured by source type.");
  if (auto big = largest_event_figure(d, data.state_snapshots(shown->run_id), shown->injection_start_s,
                                      shown->time_scale)) {
    ++drawn;
    // How far the state drawn is from the event's moment, said in the caption
    // as in the figure: snapshots are kept at the scene's snapshot_times only.
    std::string when;
    if (big->state_in_window()) {
      when = fmt::format("the stored state at t = {:.4g} s since the injection began, which lies within the "
                         "event's window ({:.4g} to {:.4g} s): the velocities are those during the event",
                         big->state_time_s, big->event_time_s, big->event_time_s + big->window_s);
    } else {
      const double gap = std::fabs(big->gap_s());
      const double mech = shown->time_scale > 0.0 ? gap / shown->time_scale : gap;
      when = fmt::format(
          "the stored state nearest the event, at t = {:.4g} s since the injection began, {:.4g} s {} the "
          "event (at {:.4g} s): {:.3g} s of mechanical time at the time scale {:g}{}, so the velocities are "
          "those of that state, not of the event's moment. A state at the event is kept by running it "
          "again with {:.6g} added to its <code>outputs.snapshot_times</code> (s of injected time, "
          "the middle of the event's window; in a study, under <code>[overrides]</code>): snapshots "
          "change nothing the run computes, so the event recurs (docs/decisions/0033)",
          big->state_time_s, gap, big->gap_s() > 0.0 ? "after" : "before", big->event_time_s, mech,
          shown->time_scale,
          big->event.duration_s > 0.0
              ? fmt::format(", {:.3g} times the event's duration", mech / big->event.duration_s)
              : std::string(),
          big->event_time_s + 0.5 * big->window_s);
    }
    h += b.figure(big->drawing, fmt::format("{}-largest", stem),
                  fmt::format("The largest event, point {}", shown->point),
                  fmt::format("The reference's Fig. 14 kind: the largest event (Mw {:.2f}, {}, M0 {:.3g} N·m/m, "
                              "{:.3g} s long, mechanical time) close up, 10 mean diameters each side of its centroid: "
                              "particles with their velocities in {}; the {} cracks of the event's "
                              "window (its duration × the time scale {:g} of injected time) strong, its moment "
                              "tensor's axes.",
                              big->event.mw, esc(big->event.type), big->event.m0, big->event.duration_s, when,
                              big->window_cracks, shown->time_scale));
  }
  const std::vector<MagnitudeRow> mags = data.magnitudes(shown->run_id);
  add(magnitude_frequency_figure(mags, shown->b_value, shown->b_a, shown->b_mc), "magnitudes",
      fmt::format("Magnitude-frequency, point {}", shown->point),
      fmt::format("Cumulative and per-bin event counts against Mw (bins of 0.1); b-value {}.", esc(b_text(*shown))));
  if (drawn == 0) h += "<p>This run stored no events to draw.</p>\n";
  if (!mags.empty()) {
    h += "<details><summary>Magnitude-frequency table</summary>\n<table class=\"field-magnitudes\">\n"
         "<tr><th>Mw (bin centre)</th><th>events in the bin</th><th>events at or above</th></tr>\n";
    for (const MagnitudeRow& m : mags) {
      h += "<tr>" + cell(fmt::format("{:.1f}", m.mw), false) + cell(std::to_string(m.count), false) +
           cell(std::to_string(m.cumulative), false) + "</tr>\n";
    }
    h += "</table></details>\n";
  }
}

void study_section(Builder& b, ReportData& data, const std::string& study,
                   const ReportOptions& opt) {
  std::vector<MapRow> rows = data.map(study);
  std::vector<RunInfo> runs = data.runs(study);
  std::map<std::string, const RunInfo*> by_id;
  for (const auto& r : runs) by_id[r.run_id] = &r;
  const std::string sid = slug(study);
  std::string& h = b.html;
  h += fmt::format("<section id=\"study-{}\">\n<h2>Study {}</h2>\n", sid, esc(study));
  std::set<std::int64_t> cells;
  for (const auto& r : rows) cells.insert(r.cell);
  h += fmt::format("<p>{} cells (a cell: a point without its seed) over {} runs: {}.</p>\n",
                   cells.size(), runs.size(), esc(status_line(runs)));

  // Interaction map panels.
  h += fmt::format("<h3 id=\"map-{}\">Interaction map</h3>\n", sid);
  auto panels = map_panels(rows);
  if (panels.empty()) h += "<p>The study has no points.</p>\n";
  int k = 0;
  for (const auto& p : panels) {
    ++k;
    SceneParams scene;
    for (const auto& r : p.rows) {
      if (auto it = by_id.find(r.run_id); it != by_id.end()) {
        scene = it->second->scene;
        break;
      }
    }
    CriteriaInputs in = criteria_inputs(scene, p.alpha, opt.criteria);
    // The laboratory's regions where the panel is on its matrix.
    const bool lab = std::any_of(p.rows.begin(), p.rows.end(), [](const MapRow& r) {
      return lab_class(r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa).has_value();
    });
    Drawing d = map_figure(p, in, lab);
    std::set<std::pair<std::int64_t, std::int64_t>> glyphs;
    for (const auto& r : p.rows) glyphs.emplace(r.cell, r.prefracture);
    b.summary.map_symbols += glyphs.size();
    std::string caption = fmt::format(
        "Outcome of every stored run for {}: Δσ against the approach angle θ, one glyph per cell "
        "(a marker for one run, a pie of the classes with the run count for several seeds).{} "
        "Criteria for these inputs: T0 = {:.3g} MPa ({}), μf = {:.2f} (material "
        "friction), cohesion c = {:.3g} MPa (α × shear/tensile bond-strength ratio × T0). "
        "Renshaw-Pollard: crossing at 90° when σH/(T0 + σh) &gt; (0.35 + 0.35/μf)/1.06, one mark "
        "per σh of the study. Blanton: crossing when Δσ &gt; −T0/(cos 2θ − b sin 2θ), b = {:.2f}. "
        "Warpinski-Teufel with fluid pressure p = σh + p_net (p_net = {:.3g} MPa) in the "
        "pre-fracture: it opens below WT-o (p &gt; σn) and slips above WT-s (|τ| &gt; c + "
        "μf(σn − p)).",
        esc(p.title()),
        lab ? " Shaded: the laboratory's outcome regions (Zhou et al. 2008 as PHYSICS.md 5 reports "
              "them: crossing only at high Δσ, 7 and 10 MPa, and θ ≥ 60°; arrest only at high Δσ and "
              "θ = 30°; dilation elsewhere); ≠ under a cell: its majority class differs from the "
              "laboratory's."
            : "",
        in.T0, esc(in.T0_source), in.mu_f, in.cohesion, in.blanton_b, in.net_pressure);
    h += b.figure(d, fmt::format("{}-map-{}", sid, k),
                  fmt::format("Interaction map of {}, panel {}", study, k), caption);
  }

  // The map as a table.
  // Every axis of the study, in the order the study lists them.
  std::vector<std::string> axis_names;
  for (const auto& r : rows) {
    for (const auto& kv : r.axes) {
      if (std::find(axis_names.begin(), axis_names.end(), kv.first) == axis_names.end()) {
        axis_names.push_back(kv.first);
      }
    }
  }
  h += "<h3>The map as a table</h3>\n<div class=\"scroll\"><table>\n<tr>";
  for (const char* c : {"point", "cell", "θ (deg)", "σH (MPa)", "σh (MPa)", "Δσ (MPa)", "α", "β",
                        "seed"}) {
    h += fmt::format("<th>{}</th>", esc(c));
  }
  for (const auto& a : axis_names) h += fmt::format("<th>axis {}</th>", esc(a));
  for (const char* c : {"fidelity", "pre-fracture", "class", "subtype", "status", "run"}) {
    h += fmt::format("<th>{}</th>", esc(c));
  }
  h += "</tr>\n";
  for (const auto& r : rows) {
    h += "<tr>";
    h += cell(std::to_string(r.point), false);
    h += cell(std::to_string(r.cell), false);
    for (const std::string& t :
         {fmt::format("{:g}", r.theta_deg), fmt::format("{:g}", r.sigma_H_MPa),
          fmt::format("{:g}", r.sigma_h_MPa), fmt::format("{:g}", r.dsigma_MPa),
          fmt::format("{:g}", r.alpha), fmt::format("{:g}", r.beta), std::to_string(r.seed)}) {
      h += cell(t, false);
    }
    for (const auto& a : axis_names) {
      auto it = std::find_if(r.axes.begin(), r.axes.end(), [&](const auto& kv) { return kv.first == a; });
      const std::string v = it == r.axes.end() ? std::string() : axis_label(a, it->second);
      // The value alone: the column names the axis.
      h += cell(v.empty() ? "—" : v.substr(v.find(" = ") + 3), false);
    }
    h += cell(r.fidelity, true);
    h += cell(std::to_string(r.prefracture), false);
    h += cell(r.cls.empty() ? "—" : r.cls, true);
    h += cell(r.subtype, true);
    h += cell(r.status, true);
    h += run_link(r.run_id);
    h += "</tr>\n";
  }
  h += "</table></div>\n";

  field_section(b, data, study, runs);

  // Metrics per run, in engineering units.
  const Units u = units_of(runs);
  const std::vector<OutcomeRow> oc = data.outcome_rows(study);
  std::map<std::string, std::vector<const OutcomeRow*>> outcomes_of;
  for (const auto& o : oc) outcomes_of[o.run_id].push_back(&o);
  h += "<h3>Metrics per run</h3>\n";
  if (oc.empty()) {
    h += "<p>No outcomes stored yet.</p>\n";
  } else {
    h += fmt::format(
        "<p>One row per run and pre-fracture (table <code>outcomes</code>; each run's page lists the "
        "rest of its metrics). Pressures in MPa, lengths in {0}, fluid volumes in {1} of out-of-plane "
        "thickness (2D), times in s of injected time since injection start{2}.</p>\n"
        "<div class=\"scroll\"><table class=\"metrics\">\n<tr>",
        u.length(), esc(u.volume()), esc(time_scale_note(runs)));
    for (const std::string& c :
         {std::string("run"), std::string("pre-fracture"), std::string("class"), std::string("arrival t_a (s)"),
          std::string("breakdown p_b (MPa)"), std::string("max pressure (MPa)"),
          fmt::format("injected ({})", u.volume()), std::string("cracks tensile"), std::string("cracks shear"),
          std::string("band cracks tensile"), std::string("band cracks shear"),
          fmt::format("band slip ({})", u.length()), std::string("band pressurised (%)"),
          fmt::format("band pore volume ({})", u.volume()), std::string("cracks beyond"),
          fmt::format("reach beyond ({})", u.length()), std::string("strands"),
          fmt::format("offset ({})", u.length()), std::string("mass balance error (%)"),
          std::string("energy balance error (%)")}) {
      h += fmt::format("<th>{}</th>", esc(c));
    }
    h += "</tr>\n";
    for (const OutcomeRow& o : oc) {
      h += "<tr>" + run_link(o.run_id) + cell(std::to_string(o.prefracture), false) +
           cell(o.subtype.empty() ? o.cls : o.cls + "/" + o.subtype, true) + cell(sig(o.reach_time_s), false) +
           cell(sig(o.breakdown_pressure_Pa / 1e6), false) + cell(sig(o.max_pressure_Pa / 1e6), false) +
           cell(sig(u.vol(o.injected_volume_m3)), false) + cell(std::to_string(o.cracks_tensile), false) +
           cell(std::to_string(o.cracks_shear), false) + cell(std::to_string(o.band_tensile_cracks), false) +
           cell(std::to_string(o.band_shear_cracks), false) + cell(sig(u.len(o.slip_m)), false) +
           cell(sig(100.0 * o.pressurised_fraction), false) + cell(sig(u.vol(o.fluid_volume_m3)), false) +
           cell(std::to_string(o.induced_cracks_beyond), false) + cell(sig(u.len(o.reach_beyond_m)), false) +
           cell(std::to_string(o.strands), false) + cell(sig(u.len(o.offset_m)), false) +
           cell(sig(100.0 * o.mass_balance_error), false) + cell(sig(100.0 * o.energy_balance_error), false) +
           "</tr>\n";
    }
    h += "</table></div>\n";
  }

  // Per-run pages: the heading names the cell and class; the figures side
  // by side, as the reference's are (the cracks over the pressure at each
  // snapshot time, the events with their tensors, pressure against time).
  h += "<h3>Runs</h3>\n";
  std::map<std::string, std::string> classes, where;
  for (const auto& r : rows) {
    if (!where.count(r.run_id)) {
      // The run's cell as a reader names it: point, cell, theta, stresses, alpha, beta, every
      // other axis, seed.
      std::string w = fmt::format("point {}, cell {}: θ = {:g}°, σH = {:g} MPa, σh = {:g} MPa, "
                                  "α = {:g}, β = {:g}",
                                  r.point, r.cell, r.theta_deg, r.sigma_H_MPa, r.sigma_h_MPa,
                                  r.alpha, r.beta);
      for (const auto& kv : r.axes) {
        if (!map_coordinate_axis(kv.first) && kv.first.find("seed") == std::string::npos) {
          w += ", " + axis_label(kv.first, kv.second);
        }
      }
      where[r.run_id] = w + fmt::format(", seed {}", r.seed);
    }
    auto& c = classes[r.run_id];
    if (r.cls.empty()) continue;
    if (!c.empty()) c += ", ";
    c += r.cls;
    if (!r.subtype.empty()) c += fmt::format("/{}", r.subtype);
  }
  for (const auto& run : runs) {
    const std::string& c = classes[run.run_id];
    h += fmt::format("<details id=\"run-{}\"><summary class=\"run-heading\">{} — <b>{}</b> "
                     "<small>run <code>{}</code></small></summary>\n",
                     slug(run.run_id), esc(where[run.run_id]),
                     esc(c.empty() ? run.status : c + (run.status == "done" ? "" : " (" + run.status + ")")),
                     esc(run.run_id));
    if (!run.reason.empty()) h += fmt::format("<p>Reason: {}</p>\n", esc(run.reason));
    RunDetail d = data.detail(run.run_id);
    const std::vector<db::StateSnapshot> states = data.state_snapshots(run.run_id);
    const std::string clocks =
        run.scene.time_scale == 1.0
            ? std::string("Times are s since injection start (<code>numerics.time_scale</code> = 1: not scaled).")
            : fmt::format(
                  "Times are injected time since injection start: the model injects {0:g} times faster "
                  "(rate × {0:g}, viscosity ÷ {0:g}: <code>numerics.time_scale</code>, docs/decisions/0009) "
                  "and reports its clocks multiplied back, so one second here is {1:.3g} s of simulated "
                  "(mechanical) time; event durations are mechanical.",
                  run.scene.time_scale, 1.0 / run.scene.time_scale);
    h += fmt::format("<p>{} cracks, {} events, {} time samples, {} snapshots stored ({} of the particles' "
                     "state). {}</p>\n",
                     d.cracks.size(), d.events.size(), d.timeseries.size(), d.snapshots, states.size(), clocks);
    const std::string stem = slug(run.run_id);
    int shown = 0;
    std::string grid;
    auto add = [&](const std::optional<Drawing>& fig, const std::string& what, const std::string& label,
                   const std::string& caption) {
      if (!fig) return;
      ++shown;
      grid += b.figure(*fig, fmt::format("{}-{}", stem, what), fmt::format("{} of run {}", label, run.run_id),
                       caption);
    };
    const double p_scale = pressure_scale(states);
    PressureMarks marks;
    for (std::size_t si = 0; si < states.size(); ++si) {
      const double t = states[si].state.time;
      marks.snapshot_times.push_back(t);
      add(snapshot_figure(run, d, states[si], p_scale), fmt::format("snapshot-{}", si),
          fmt::format("Cracks and pressure at t = {}", time_text(t)),
          fmt::format("Snapshot {} of {}{}: the cracks made by t = {} (tensile blue, shear vermilion "
                      "with a square) over the fluid pressure next to each particle (disc area ∝ p, one "
                      "scale for the run's panels); pre-fracture particles grey, its band dashed, the "
                      "borehole white.",
                      si + 1, states.size(),
                      run.scene.snapshot_times.empty()
                          ? std::string()
                          : fmt::format(" (the study asked for t = {} s)", esc(run.scene.snapshot_times)),
                      time_text(t)));
    }
    add(event_tensor_figure(run, d), "events", "Events and moment tensors",
        "Each event at its centroid: its source type by marker and colour (size by Mw), its moment "
        "tensor's principal axes at its largest M0 (tension outward, compression inward dashed, "
        "length ∝ |eigenvalue|), over the run's cracks (faint).");
    for (const OutcomeRow* o : outcomes_of[run.run_id]) {
      if (std::isfinite(o->breakdown_pressure_Pa)) marks.breakdown_Pa = o->breakdown_pressure_Pa;
      if (std::isfinite(o->reach_time_s)) marks.arrivals.emplace_back(o->prefracture, o->reach_time_s);
    }
    add(pressure_time_figure(d, marks), "pressure-time", "Pressure against time",
        "Borehole pressure; the breakdown pressure (the peak before the first 10 % fall that comes "
        "with new cracks, read on every step, so it can stand above the sampled curve) dotted, its time "
        "on the samples as a diamond; the fracture's arrival at each pre-fracture dashed; the snapshot "
        "panels' times faint.");
    add(crack_count_figure(d), "cracks", "Cracks against time", "Cumulative tensile, shear and all cracks.");
    if (shown == 0) {
      h += "<p>Nothing stored to draw for this run yet.</p>\n";
    } else {
      h += "<div class=\"run-figures\">\n" + grid + "</div>\n";
    }
    for (const OutcomeRow* o : outcomes_of[run.run_id]) {
      const auto metrics = data.outcome_metrics(run.run_id, o->prefracture);
      if (metrics.empty()) continue;
      h += fmt::format("<details class=\"run-metrics\"><summary>Every metric of pre-fracture {} "
                       "(<code>outcomes.metrics_json</code>)</summary>\n<div class=\"scroll\"><table>\n"
                       "<tr><th>metric</th><th>value</th><th>unit</th></tr>\n",
                       o->prefracture);
      for (const auto& [name, value] : metrics) {
        const Quantity q = quantity(name, value, u);
        h += "<tr>" + cell(q.name, true) + cell(q.value, !q.numeric) + cell(q.unit, true) + "</tr>\n";
      }
      h += "</table></div></details>\n";
    }
    h += "</details>\n";
  }

  // Provenance.
  h += "<h3>Provenance</h3>\n";
  if (runs.empty()) {
    h += "<p>No runs.</p>\n";
  } else {
    h += "<p>Simulated time: the mechanical time of every phase (confinement included), not scaled "
         "by the time scale.</p>\n<div class=\"scroll\"><table class=\"provenance\">\n<tr>";
    for (const auto& c : runs.front().provenance_columns) h += fmt::format("<th>{}</th>", esc(provenance_header(c)));
    h += "</tr>\n";
    for (const auto& run : runs) {
      h += "<tr>";
      for (std::size_t i = 0; i < run.provenance.size(); ++i) {
        const std::string& col = run.provenance_columns[i];
        if (i == 0) {
          h += run_link(run.provenance[i]);
        } else {
          h += cell(provenance_value(col, run.provenance[i]), !provenance_numeric(col));
        }
      }
      h += "</tr>\n";
    }
    h += "</table></div>\n";
  }
  h += "</section>\n";
}

// Fidelity order, coarse to fine; unknown names sort last.
int fidelity_rank(const std::string& f) {
  static const std::array<const char*, 4> order{"draft", "fast", "standard", "paper"};
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (f == order[i]) return static_cast<int>(i);
  }
  return static_cast<int>(order.size());
}

struct CellResult {
  std::string cls;
  double breakdown = 0.0, cracks = 0.0, wall = 0.0;
  std::optional<double> mw_min, mw_max;
};

// "Speed and accuracy": studies stored at several fidelities (NAME and
// NAME@FIDELITY, as `fracmap run --fidelity` registers them) compared with
// the finest one stored, cell by cell (same point, seed and pre-fracture).
void speed_accuracy_section(Builder& b, ReportData& data, const std::vector<std::string>& studies) {
  std::map<std::string, std::vector<std::string>> groups;
  for (const auto& s : studies) groups[s.substr(0, s.find('@'))].push_back(s);
  std::string out;
  for (const auto& [base, names] : groups) {
    // fidelity -> cell key -> result
    std::map<std::string, std::map<std::string, CellResult>> by_fid;
    std::map<std::string, std::string> study_of;  // fidelity -> the study stored at it
    for (const auto& name : names) {
      db::QueryResult q = db::run_query(
          data.connection(),
          fmt::format("SELECT m.point, m.seed, m.prefracture, m.fidelity, m.class, "
                      "o.breakdown_pressure_Pa, o.cracks_tensile + o.cracks_shear, r.wall_s, "
                      "(SELECT min(mw) FROM events e WHERE e.run_id = m.run_id), "
                      "(SELECT max(mw) FROM events e WHERE e.run_id = m.run_id) "
                      "FROM interaction_map m JOIN runs r ON r.run_id = m.run_id "
                      "LEFT JOIN outcomes o ON o.run_id = m.run_id AND o.prefracture = m.prefracture "
                      "WHERE m.study = {} AND r.status = 'done'",
                      sql_quote(name)));
      for (const auto& row : q.rows) {
        std::string key = fmt::format("{}/{}/{}", value_int(row[0]), value_int(row[1]), value_int(row[2]));
        CellResult c;
        c.cls = value_text(row[4]);
        c.breakdown = value_double(row[5]);
        c.cracks = value_double(row[6]);
        c.wall = value_double(row[7]);
        if (!std::holds_alternative<std::monostate>(row[8])) c.mw_min = value_double(row[8]);
        if (!std::holds_alternative<std::monostate>(row[9])) c.mw_max = value_double(row[9]);
        by_fid[value_text(row[3])][key] = c;
        study_of.emplace(value_text(row[3]), name);
      }
    }
    if (by_fid.size() < 2) continue;
    std::vector<std::string> fids;
    for (const auto& [f, cells] : by_fid) fids.push_back(f);
    std::sort(fids.begin(), fids.end(), [](const std::string& x, const std::string& y) {
      return fidelity_rank(x) != fidelity_rank(y) ? fidelity_rank(x) < fidelity_rank(y) : x < y;
    });
    const std::string& ref = fids.back();
    const auto& ref_cells = by_fid[ref];
    out += fmt::format("<h3>{}</h3>\n<p>Reference: fidelity {} ({} cells done). Deviations are "
                       "means over the cells done at both fidelities: |x − x_ref| / x_ref for "
                       "breakdown pressure and crack count, |Mw − Mw_ref| for the magnitude "
                       "range ends (M0 per metre of thickness, 2D).</p>\n",
                       esc(base), esc(ref), ref_cells.size());
    out += "<div class=\"scroll\"><table>\n<tr>";
    for (const char* c : {"fidelity", "runs done", "wall per run (s)", "wall, study (s, serial)",
                          "cells compared", "same class", "breakdown dev.", "crack count dev.",
                          "Mw min dev.", "Mw max dev."}) {
      out += fmt::format("<th>{}</th>", esc(c));
    }
    out += "</tr>\n";
    for (const auto& f : fids) {
      const auto& cells = by_fid[f];
      double wall = 0.0;
      for (const auto& [k, c] : cells) wall += c.wall;
      int compared = 0, same = 0, nb = 0, nc = 0, nmin = 0, nmax = 0;
      double db_ = 0.0, dc = 0.0, dmin = 0.0, dmax = 0.0;
      for (const auto& [k, c] : cells) {
        auto it = ref_cells.find(k);
        if (it == ref_cells.end()) continue;
        const CellResult& r = it->second;
        ++compared;
        same += c.cls == r.cls;
        if (r.breakdown > 0.0) { db_ += std::fabs(c.breakdown - r.breakdown) / r.breakdown; ++nb; }
        if (r.cracks > 0.0) { dc += std::fabs(c.cracks - r.cracks) / r.cracks; ++nc; }
        if (c.mw_min && r.mw_min) { dmin += std::fabs(*c.mw_min - *r.mw_min); ++nmin; }
        if (c.mw_max && r.mw_max) { dmax += std::fabs(*c.mw_max - *r.mw_max); ++nmax; }
      }
      auto pct = [](double v, int n) { return n ? fmt::format("{:.1f} %", 100.0 * v / n) : std::string("—"); };
      auto mag = [](double v, int n) { return n ? fmt::format("{:.2f}", v / n) : std::string("—"); };
      out += "<tr>" + cell(f, true) + cell(std::to_string(cells.size()), false) +
             cell(cells.empty() ? "—" : fmt::format("{:.1f}", wall / static_cast<double>(cells.size())), false) +
             cell(fmt::format("{:.0f}", wall), false) + cell(std::to_string(compared), false) +
             cell(compared ? fmt::format("{} ({:.0f} %)", same, 100.0 * same / compared) : "—", false) +
             cell(pct(db_, nb), false) + cell(pct(dc, nc), false) + cell(mag(dmin, nmin), false) +
             cell(mag(dmax, nmax), false) + "</tr>\n";
    }
    out += "</table></div>\n";
    // Which cells changed class against the reference (fracmap compare).
    for (const auto& f : fids) {
      if (f == ref || !study_of.count(f) || !study_of.count(ref)) continue;
      const Comparison c = compare_studies(data, study_of[f], study_of[ref]);
      out += b.figure(difference_figure(c), fmt::format("{}-vs-{}", slug(study_of[f]), slug(study_of[ref])),
                      fmt::format("Difference map {} against {}", study_of[f], study_of[ref]),
                      fmt::format("Cells of {} (left half) against {} (right half): each side's "
                                  "majority class over its seeds; ringed where it changed ({} of {} "
                                  "cells). Also <code>fracmap compare {} {}</code>.",
                                  esc(study_of[f]), esc(study_of[ref]), c.changed(), c.compared(),
                                  esc(study_of[f]), esc(study_of[ref])));
    }
  }
  if (out.empty()) return;
  b.html += "<section id=\"speed-accuracy\">\n<h2>Speed and accuracy</h2>\n<p>Studies stored at "
            "several fidelities (<code>fracmap run FILE --fidelity NAME</code> records NAME@FIDELITY), "
            "each against the finest fidelity stored. Wall times are per run as measured by the "
            "runner; the study figure is their sum (divide by -j for concurrent runs).</p>\n";
  b.html += out;
  b.html += "</section>\n";
}

}  // namespace

std::string default_out_dir(const std::string& db_path, const std::optional<std::string>& study) {
  fs::path p(db_path);
  fs::path dir = p.parent_path() / fmt::format("{}-report", p.stem().string());
  if (study) dir /= slug(*study);
  return dir.string();
}

ReportSummary build_report(const ReportOptions& options) {
  ReportData data(options.db_path);
  std::vector<std::string> all = data.studies();
  std::vector<std::string> studies;
  if (options.study) {
    if (std::find(all.begin(), all.end(), *options.study) == all.end()) {
      std::string known;
      for (const auto& s : all) {
        if (!known.empty()) known += ", ";
        known += s;
      }
      throw ReportError(fmt::format("study '{}' is not in '{}' (studies: {})", *options.study,
                                    options.db_path, known.empty() ? "none" : known));
    }
    studies.push_back(*options.study);
  } else {
    studies = all;
  }
  fs::path out = options.out_dir.empty() ? fs::path(default_out_dir(options.db_path, options.study))
                                         : fs::path(options.out_dir);
  fs::create_directories(out / "figures");

  Builder b(options, out);
  std::string title =
      options.study ? fmt::format("fracmap report: {}", *options.study) : "fracmap report";
  std::string& h = b.html;
  h += "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
       "<meta charset=\"utf-8\"/>\n<meta name=\"viewport\" content=\"width=device-width\"/>\n";
  h += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n", esc(title), kCss);
  h += fmt::format("<h1>{}</h1>\n", esc(title));
  h += fmt::format(
      "<p>Rebuilt by <code>fracmap report</code> from the database <code>{}</code> alone. "
      "Figures are inline SVG; each has a PNG copy under <code>figures/</code>.</p>\n",
      esc(fs::path(options.db_path).filename().string()));
  if (studies.empty()) h += "<p>The database holds no study yet.</p>\n";
  h += "<nav><ul>\n";
  for (const auto& s : studies) {
    h += fmt::format("<li><a href=\"#study-{}\">{}</a></li>\n", slug(s), esc(s));
  }
  h += "</ul></nav>\n";
  for (const auto& s : studies) study_section(b, data, s, options);
  // With --study, its fidelity siblings (same name before '@') join the comparison.
  std::vector<std::string> related;
  for (const auto& s : all) {
    auto base = [](const std::string& n) { return n.substr(0, n.find('@')); };
    if (!options.study || base(s) == base(*options.study)) related.push_back(s);
  }
  speed_accuracy_section(b, data, related);
  h += "</body>\n</html>\n";

  fs::path index = out / "index.html";
  {
    std::ofstream f(index, std::ios::binary | std::ios::trunc);
    f << h;
    f.close();
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", index.string()));
  }
  b.summary.index_html = index.string();
  b.summary.studies = studies;
  return b.summary;
}

}  // namespace fracmap::report
