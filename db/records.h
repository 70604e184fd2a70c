#pragma once
// What the orchestrator hands the database writer: plain values, SI units.
// Energies, moments and magnitudes are per metre of out-of-plane thickness.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/bonds.h"

namespace fracmap::db {

enum class RunStatus : std::uint8_t { pending, running, done, failed, interrupted };
enum class OutcomeClass : std::uint8_t { cross, dilate, arrest, not_reached, undecided };
enum class EventType : std::uint8_t { shear, explosive, implosive };

// The spellings stored in the database.
std::string_view to_string(RunStatus s);
std::string_view to_string(OutcomeClass c);
std::string_view to_string(EventType t);
std::optional<RunStatus> parse_run_status(std::string_view s);

// One point of an expanded study: its axis values and the run it needs.
struct PointRecord {
  std::int64_t index = 0;       // point number, stable (docs/decisions/0019)
  std::int64_t cell = 0;        // cell number: the point without its seed
  std::string axes_json;        // axis values as the study wrote them, e.g. {"theta_deg":30}
  std::string run_id;
  std::string scene_json;       // resolved scene, canonical JSON (see scene_json.h)
};

struct StudyRecord {
  std::string name;
  std::string text;             // the study file, verbatim
  std::vector<PointRecord> points;
  std::string scene_text{};     // the scene file its `scene` names, verbatim; empty: a preset
};

struct Provenance {
  std::string model_version;
  std::string git_commit;
  std::string compiler;
  std::vector<std::pair<std::string, std::string>> libraries;  // name, version
  std::string host;
  int threads = 1;              // intra-run threads
  std::int64_t peak_memory_bytes = 0;
};

struct Timings {
  double wall_s = 0.0;
  double simulated_time_s = 0.0;
  std::int64_t steps = 0;
  std::int64_t particles = 0;
};

// Classification of one pre-fracture and every metric behind it.
struct OutcomeRecord {
  int prefracture = 0;
  OutcomeClass cls = OutcomeClass::not_reached;
  std::string subtype;          // empty: none
  std::int64_t induced_cracks_beyond = 0;  // induced cracks on the far side, past the threshold
  double reach_beyond_m = 0.0;  // furthest induced crack beyond the pre-fracture
  std::int64_t strands = 0;     // distinct crossing strands
  std::optional<double> offset_m;  // re-initiation offset along the pre-fracture
  double pressurised_fraction = 0.0;  // of the pre-fracture length with P > sigma_n
  double fluid_volume_m3 = 0.0; // fluid inside the band
  std::int64_t band_tensile_cracks = 0;
  std::int64_t band_shear_cracks = 0;
  double slip_m = 0.0;          // shear slip along the pre-fracture
  std::optional<double> reach_time_s;         // hydraulic fracture reaches it
  std::optional<double> breakdown_pressure_Pa;
  double max_pressure_Pa = 0.0;
  double injected_volume_m3 = 0.0;
  std::optional<double> mass_balance_error;    // -, relative
  std::optional<double> energy_balance_error;  // -, relative
  std::int64_t cracks_tensile = 0;  // whole specimen
  std::int64_t cracks_shear = 0;
  std::string metrics_json;     // anything else, a JSON object; empty: none
};

struct EventRecord {
  double time_s = 0.0;
  double x_m = 0.0, y_m = 0.0;  // centroid
  double duration_s = 0.0;
  std::int64_t n_cracks = 0, n_tensile = 0, n_shear = 0;
  double m11 = 0.0, m12 = 0.0, m22 = 0.0;  // N*m per m, at the largest M0
  double m0_Nm_per_m = 0.0;
  double mw = 0.0;
  EventType type = EventType::shear;
};

struct TimeSample {
  double t_s = 0.0;
  double injection_pressure_Pa = 0.0;
  double injected_volume_m3 = 0.0;
  std::int64_t cracks_tensile = 0, cracks_shear = 0, events = 0;
  // Energies (J per m); absent when the scene does not track them.
  std::optional<double> boundary_work_J, fluid_work_J, strain_J, kinetic_J, damping_J,
      friction_J, released_J;
};

struct SnapshotRecord {
  double time_s = 0.0;
  std::string kind;             // e.g. "state"
  bool binary = false;          // false: payload is JSON text
  std::string payload;          // JSON text, or raw bytes when binary
};

// Everything a finished run writes, in one transaction.
// Results of the whole run (table run_results, one row per done run): they
// exist whether or not the scene has a pre-fracture (a breakdown study has
// none).
struct RunResults {
  std::optional<double> breakdown_pressure_Pa;  // none: no injection
  std::optional<double> max_pressure_Pa;        // none: no injection
  std::optional<double> injected_volume_m3;
  std::optional<double> mass_balance_error;     // -, relative
  std::optional<double> energy_balance_error;   // -, relative
  std::int64_t cracks_tensile = 0;
  std::int64_t cracks_shear = 0;
  std::int64_t events = 0;                      // stored events (finite magnitude)
  // Fluid accounting (none without injection), m^3 per metre.
  std::optional<double> fluid_at_walls_m3;      // sealed boundary: fluid of pores at the walls
  std::optional<double> fluid_enclosed_m3;      // pores closed off from outside at rebuilds
  std::optional<std::int64_t> borehole_relocations;
  std::optional<bool> cavitation;               // the scene clamped pressure at 0
  std::optional<double> decided_at_s;           // injection.until = "decided": when it stopped
};

// The field figures of a run (tables field_results and field_magnitudes,
// docs/decisions/0026): a done run whose scene injects against a
// pre-fracture (the fault: the first one). engine/field_metrics.h defines
// each figure.
struct FieldMagnitudeBin {
  double mw = 0.0;              // bin centre (bins of 0.1)
  std::int64_t count = 0;       // events in [mw - 0.05, mw + 0.05)
  std::int64_t cumulative = 0;  // events at or above the bin's lower edge
};

struct FieldRecord {
  std::string fault_class;      // the first pre-fracture's class (outcomes.class)
  std::int64_t events = 0;      // every clustered event, zero-moment ones included
  std::int64_t events_shear = 0, events_explosive = 0, events_implosive = 0;
  std::int64_t events_with_mw = 0;   // finite magnitude: the run's rows in `events`
  double shear_share = 0.0;     // -, shear over all events (0 without events)
  std::optional<double> mw_min, mw_max;  // none without a finite magnitude
  // Gutenberg-Richter fit (engine/magnitudes.h): mc by maximum curvature;
  // b, its standard error and a only with enough events above mc.
  std::optional<double> b_mc;
  std::int64_t b_events = 0;    // events at or above mc - bin/2
  std::optional<double> b_value, b_sigma, b_a;
  double max_pressure_Pa = 0.0;  // borehole
  double injected_volume_m3 = 0.0;
  double injection_start_s = 0.0;  // s, when the injection began: crack and event times are this
                                   // plus injected time since
  double half_length_cracks_m = 0.0, half_length_events_m = 0.0, half_length_fluid_m = 0.0;
  std::int64_t events_beyond_fault = 0;
  double fault_fluid_m3 = 0.0, beyond_fault_fluid_m3 = 0.0, leaked_fluid_m3 = 0.0;
  double leaked_share = 0.0;    // -, leaked over injected
  std::vector<FieldMagnitudeBin> magnitudes;  // lowest first
};

struct RunRecord {
  std::string run_id;           // must be registered (register_study) first
  RunStatus status = RunStatus::done;  // done or failed
  std::string reason;           // for failed: the cause and step
  Timings timings;
  Provenance provenance;
  RunResults results;
  std::vector<OutcomeRecord> outcomes;
  std::vector<engine::Crack> cracks;
  std::vector<EventRecord> events;
  std::vector<TimeSample> timeseries;
  std::vector<SnapshotRecord> snapshots;
  std::optional<FieldRecord> field;  // done runs with a fault and fluid only
};

}  // namespace fracmap::db
