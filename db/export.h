#pragma once
// `fracmap export --csv DIR`: runs.csv, run_results.csv, outcomes.csv, events.csv,
// map.csv (the interaction_map view with a column "axis NAME" per study axis) and
// cells.csv (the interaction_cells view), RFC 4180,
// read through a guarded read-only connection.
#include <string>
#include <vector>

namespace fracmap::db {

// Writes the files into dir (created if needed); returns their paths.
// Throws NotFound / SchemaError for the database, Error for I/O.
std::vector<std::string> export_csv(const std::string& db_path, const std::string& dir);

}  // namespace fracmap::db
