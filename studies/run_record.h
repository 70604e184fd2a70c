#pragma once
// Engine results -> database records: what one finished run stores
// (run-level results, one outcome row per pre-fracture with its metrics
// JSON, seismic events, time series, snapshots, the final pressure field
// and the band traces the classification read), and a study's record.
// The runner (runner.cpp) schedules; this file only translates.
#include <string>

#include "db/json_text.h"
#include "db/records.h"
#include "db/snapshot_payload.h"
#include "engine/simulation.h"
#include "studies/study.h"

namespace fracmap::study {

// The record of `point`'s finished run. Sets `error` (and returns what it
// has so far) on a value the database must not hold: non-finite snapshot
// or pressure-field values, a band trace that cannot be written.
db::RunRecord make_run_record(const StudyPoint& point, const engine::SimulationResult& r,
                              const db::Provenance& provenance, const db::SnapshotExtras& extras,
                              std::string& error);

// What registering `study` writes (its text, points with their numbers and
// cells, run ids), as the runner registers it once number_study
// (studies/cells.h) has given it the database's numbers.
db::StudyRecord study_record(const Study& study);

// The decision's times and fronts (dilation_time_s ... away_pressure_Pa), in
// the stored order: the outcome metrics JSON and `scene --json` both write
// them.
db::JsonObject& add_decision_metrics(db::JsonObject& j, const engine::PrefractureMetrics& m);

}  // namespace fracmap::study
