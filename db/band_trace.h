#pragma once
// A pre-fracture's band trace (engine::BandSample over the run) as the
// JSON payload of a `snapshots` row of kind "band_trace", one row per
// pre-fracture, time_s the last sample's. Flat arrays, so SQL can read
// them with json_each:
//   {"prefracture": k, "bins": B, "samples": S,
//    "t_s": [S], "injected_m3": [S], "borehole_Pa": [S],
//    "pressure_Pa": [S*B], "volume_m3": [S*B], "fluid_m3": [S*B], "peak_Pa": [S*B]}
// sample-major (sample s, bin b at s*B + b); fluid_m3 may be empty, and
// peak_Pa (the highest pore pressure per bin, rules 3) is empty or absent
// in traces of model 7.
#include <cstddef>
#include <string>
#include <vector>

#include "db/sqlite.h"
#include "engine/classify.h"

namespace fracmap::db {

inline constexpr const char* kSnapshotKindBandTrace = "band_trace";

// Throws Error when a value is not finite (nothing non-finite is stored).
std::string band_trace_json(std::size_t prefracture, const std::vector<engine::BandSample>& trace);

// The stored trace of one run's pre-fracture; empty when there is none.
// `guarded` is a connection from open_guarded() (reads only).
std::vector<engine::BandSample> read_band_trace(Connection& guarded, const std::string& run_id,
                                                std::size_t prefracture);

}  // namespace fracmap::db
