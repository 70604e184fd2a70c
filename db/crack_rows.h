#pragma once
// A run's stored cracks read back as the engine's records, in the order they
// formed: the one reader behind the report's crack figures and the VTK export.
#include <string>
#include <vector>

#include "db/query.h"
#include "engine/bonds.h"

namespace fracmap::db {

// Every crack of `run_id` (table cracks, ordered by seq); empty when none.
std::vector<engine::Crack> read_cracks(Connection& db, const std::string& run_id);

}  // namespace fracmap::db
