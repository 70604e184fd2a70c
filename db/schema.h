#pragma once
// The fracmap database file: identity, schema version and migrations.
//
// Identity: PRAGMA application_id = kApplicationId ("FRMP" in ASCII). A file
// with any other application_id (or a non-empty SQLite file without one) is
// refused. PRAGMA user_version is the schema version: migration i (0-based)
// takes version i to i+1; a file newer than this binary is refused.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "db/sqlite.h"

namespace fracmap::db {

inline constexpr std::int32_t kApplicationId = 0x46524D50;  // 'F' 'R' 'M' 'P'

// The tables that hold a run's own rows, keyed by run_id beside the runs
// row: what writing a run replaces and what `fracmap merge` copies.
inline constexpr std::array<const char*, 8> kRunRowTables = {
    "run_results", "outcomes",      "cracks",        "events",
    "timeseries",  "snapshots",     "field_results", "field_magnitudes"};

// SQL text of each migration, in order; migrations()[i] goes from i to i+1.
const std::vector<std::string>& migrations();
// The schema version this binary writes (= migrations().size()).
int schema_version();

struct WriteOptions {
  int busy_timeout_ms = 10000;
  int target_version = -1;  // -1: latest; tests stop earlier to test upgrades
};

// Opens (creating if absent) the write connection: checks identity, refuses
// newer files, switches to WAL, applies pending migrations, enables foreign
// keys. Throws SchemaError for foreign or newer files and for files whose
// tables do not match the version they state, Error otherwise.
Connection open_for_write(const std::string& path, const WriteOptions& options = {});

// Opens a read-only connection (SQLITE_OPEN_READONLY; never creates the
// file). Throws NotFound if the file is missing, SchemaError if it is not a
// fracmap database or is newer than this binary.
Connection open_read_only(const std::string& path, int busy_timeout_ms = 10000);

}  // namespace fracmap::db
