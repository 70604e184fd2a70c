#pragma once
// The field figures of a finished run as the database stores them
// (db::FieldRecord; tables field_results and field_magnitudes,
// docs/decisions/0026).
#include <optional>

#include "db/records.h"
#include "engine/scene.h"
#include "engine/simulation.h"

namespace fracmap::study {

// For a run whose scene injects against a pre-fracture (the fault: the
// first one) and that has its outcome; nullopt otherwise. (borehole_x,
// borehole_y): the borehole centre, the specimen box's centre.
std::optional<db::FieldRecord> field_record(const engine::Scene& scene, const engine::SimulationResult& r,
                                            double borehole_x, double borehole_y);

}  // namespace fracmap::study
