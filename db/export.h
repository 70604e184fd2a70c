#pragma once
// `fracmap export --csv DIR [--study NAME]`: the database as RFC 4180 CSV,
// read in one snapshot through a read-only connection:
//   runs.csv, run_results.csv, outcomes.csv   one row per run (per pre-fracture)
//   points.csv     the study points: study, point, cell, seed, run, status and a
//                  column "axis NAME" per study axis
//   map.csv        the interaction_map view with the same axis columns
//   cells.csv      the interaction_cells view (class counts and shares per cell)
//                  with a column "axis NAME" per axis other than the seed
//   timeseries.csv, cracks.csv, events.csv   every row of the runs
//   field_results.csv, field_magnitudes.csv, field_runs.csv   the field figures
//                  (schema 7, docs/decisions/0026), only when the selection has
//                  field results
// With a study, every file holds only that study's rows (its points' runs).
#include <string>
#include <vector>

#include "db/sqlite.h"

namespace fracmap::db {

// What the export was asked for does not exist (a study, a run): exit 2.
struct ExportError : Error {
  using Error::Error;
};

// Writes the files into dir (created if needed); returns their paths.
// An empty study exports everything; an unknown one throws ExportError naming
// the studies there are. Throws NotFound / SchemaError for the database,
// Error for I/O.
std::vector<std::string> export_csv(const std::string& db_path, const std::string& dir,
                                    const std::string& study = {});

// "'text'" with quotes doubled: a value spliced into fixed SQL.
std::string sql_literal(const std::string& text);

}  // namespace fracmap::db
