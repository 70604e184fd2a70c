#pragma once
// The report's figures, each drawn once into a Drawing.
#include <optional>
#include <string>
#include <vector>

#include "report/criteria.h"
#include "report/data.h"
#include "report/drawing.h"
#include "report/plot.h"

namespace fracmap::report {

// How a map cell is drawn: by class when it has an outcome, else by status.
struct CellStyle {
  std::string key;    // cross, dilate, arrest, undecided, not_reached, failed, pending
  std::string label;  // legend text
  Marker marker;
  Rgb colour;
  bool filled;
};
CellStyle cell_style(const MapRow& row);
// One-letter mark of a crossing subtype (single s, multiple m, offset o).
std::string subtype_letter(const std::string& subtype);

struct MapPanel {
  double alpha = 0.0, beta = 0.0;
  std::string fidelity;
  std::vector<MapRow> rows;
};
// Panels by (alpha, beta, fidelity), in sorted order.
std::vector<MapPanel> map_panels(const std::vector<MapRow>& rows);

// dsigma against theta with one symbol (an SVG group of class "map-symbol"
// with data-run, data-class, data-point) per row, and the analytic criteria.
Drawing map_figure(const MapPanel& panel, const CriteriaInputs& in);

// Per-run figures; nullopt when the run has nothing to show for it.
std::optional<Drawing> crack_field_figure(const RunInfo& run, const RunDetail& d);
std::optional<Drawing> pressure_field_figure(const RunInfo& run, const RunDetail& d);
std::optional<Drawing> events_figure(const RunInfo& run, const RunDetail& d);
std::optional<Drawing> moment_tensor_figure(const RunInfo& run, const RunDetail& d);
std::optional<Drawing> history_figure(const RunDetail& d);

}  // namespace fracmap::report
