#pragma once
// The report's figures, each drawn once into a Drawing.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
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

// "viscosity_mPa_s" and "10" -> "viscosity = 10 mPa·s": an axis named as
// the study wrote it, its unit suffix read as a unit.
std::string axis_label(const std::string& axis, const std::string& value);

// An axis that moves one of the map's own coordinates, by its name: theta,
// a stress (sigma, stress), alpha or beta.
bool map_coordinate_axis(const std::string& axis);

// Axes of the study that the map's coordinates (theta, the stresses, alpha,
// beta, fidelity, seed) do not resolve: somewhere two points at the same
// coordinates differ in them. Each value of these gets panels of its own.
std::vector<std::string> panel_axes(const std::vector<MapRow>& rows);

struct MapPanel {
  double alpha = 0.0, beta = 0.0;
  std::string fidelity;
  std::vector<std::pair<std::string, std::string>> axes;  // panel_axes and their values here
  std::vector<MapRow> rows;
  std::string title() const;  // "α = 0.5, β = 2, fidelity fast, viscosity = 10 mPa·s"
};
// Panels by (alpha, beta, fidelity, the panel_axes values), in sorted order
// (numbers by value).
std::vector<MapPanel> map_panels(const std::vector<MapRow>& rows);

// dsigma against theta with one glyph per cell and pre-fracture (an SVG group
// of class "map-symbol" with data-cell, data-runs, data-class, data-split,
// data-point), and the analytic criteria. A cell of one run is the class's
// marker (data-run names it); a cell of several runs a pie of the class
// split with the run count beside it (data-class: the majority, or "mixed").
// `lab` adds the laboratory's outcomes (PHYSICS.md 5) as a reference layer.
Drawing map_figure(const MapPanel& panel, const CriteriaInputs& in, bool lab = false);

// The laboratory's class (Zhou et al. 2008 as PHYSICS.md 5 reports it) at
// a cell of its matrix: cross at theta >= 60 and high dsigma (7 and 10
// MPa), arrest at theta 30 and high dsigma, dilate elsewhere; nullopt off
// the matrix (theta 30/60/90, the four stress pairs).
std::optional<std::string> lab_class(double theta_deg, double sigma_H_MPa, double sigma_h_MPa);

// Per-run figures, compact panels (about 430 px wide) that the run's page
// sets side by side; nullopt when the run has nothing to show for it.
//
// A time for a title or key: "0.35 s", "10800 s (3 h)" (no exponent).
std::string time_text(double t_s);
// The largest pore pressure of a run's states (its panels share one scale).
double pressure_scale(const std::vector<db::StateSnapshot>& states);
// The cracks made by the time of one stored state (the first
// `snap.state.cracks` of d.cracks, which are in time order) over its fluid
// pressure, disc area ∝ p / p_scale; pre-fracture particles grey.
std::optional<Drawing> snapshot_figure(const RunInfo& run, const RunDetail& d, const db::StateSnapshot& snap,
                                       double p_scale);
// Each event at its centroid: its source type's marker (size by Mw) and its
// moment tensor's principal axes, over the run's cracks (faint).
std::optional<Drawing> event_tensor_figure(const RunInfo& run, const RunDetail& d);
// What the pressure-time plot marks (times in s since injection start).
struct PressureMarks {
  std::optional<double> breakdown_Pa;                       // outcomes.breakdown_pressure_Pa
  std::vector<std::pair<std::int64_t, double>> arrivals;     // pre-fracture, outcomes.reach_time_s
  std::vector<double> snapshot_times;                       // the stored states drawn beside
};
// The time of the breakdown on the sampled series: the highest sample
// before the pressure first falls below 90 % of breakdown_Pa after reaching
// it (the engine's rule, read on every step, simulation.cpp); nullopt when
// no sample reaches 90 % of it.
std::optional<double> breakdown_time(const std::vector<TimeRow>& ts, double breakdown_Pa);
// Borehole pressure against time with the breakdown (level and time), each
// arrival at a pre-fracture and the snapshot times marked.
std::optional<Drawing> pressure_time_figure(const RunDetail& d, const PressureMarks& marks);
// Cumulative tensile, shear and all cracks against time.
std::optional<Drawing> crack_count_figure(const RunDetail& d);

// The field section's figures (issue 21, the reference's Fig. 12-14); axes
// in metres for a field slice. Events over the cracks and the fluid pressure
// of the latest state, marker by source type, size by Mw:
// (Frames on the injection's cracks, the events and the fault, not the whole slice.)
std::optional<Drawing> field_events_figure(const RunInfo& run, const RunDetail& d, double injection_start_s);
// Each event's moment-tensor principal axes, coloured by source type:
std::optional<Drawing> field_sources_figure(const RunInfo& run, const RunDetail& d, double injection_start_s);
// The largest event close up: particles, their velocities in the stored
// state nearest the event's time, the cracks of its window (duration x
// time_scale of injected time: durations are mechanical), its tensor.
struct LargestEvent {
  Drawing drawing;
  EventRow event;
  double state_time_s = 0.0;   // the state drawn, s since injection start
  double event_time_s = 0.0;   // the event, likewise
  double window_s = 0.0;       // the event's window in injected time: duration x time_scale
  std::size_t window_cracks = 0;  // cracks in the frame within [time, time + duration]
  // The state drawn lies within the event's window: its velocities are those
  // of the event's moment, not of a state before or after it.
  bool state_in_window() const {
    return state_time_s >= event_time_s && state_time_s <= event_time_s + window_s;
  }
  // State time less event time, s of injected time (positive: after the event).
  double gap_s() const { return state_time_s - event_time_s; }
};
std::optional<LargestEvent> largest_event_figure(const RunDetail& d,
                                                 const std::vector<db::StateSnapshot>& states,
                                                 double injection_start_s, double time_scale);
// log10 of the cumulative and per-bin counts against Mw, the fit's line
// where b_value is finite.
std::optional<Drawing> magnitude_frequency_figure(const std::vector<MagnitudeRow>& bins, double b_value,
                                                  double b_a, double b_mc);

}  // namespace fracmap::report
