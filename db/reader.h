#pragma once
// Read-only access for status, query and report. Each Reader holds its own
// SQLITE_OPEN_READONLY connection; in WAL mode it reads a consistent
// snapshot while the writer commits. Not shared between threads.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "db/records.h"
#include "db/sqlite.h"

namespace fracmap::db {

// Run counts indexed by RunStatus.
using StatusCounts = std::array<std::int64_t, 5>;

struct StudyProgress {
  std::string study;
  StatusCounts counts{};  // distinct runs of its points, by status
  std::int64_t points = 0;
};

struct StatusReport {
  StatusCounts runs{};  // every run in the database
  std::vector<StudyProgress> studies;  // by name
};

// A study's numbering as stored (docs/decisions/0019).
struct StoredPoint {
  std::int64_t point = 0, cell = 0, seed = 0;
  std::string run_id;
};
struct StudyNumbering {
  std::vector<StoredPoint> points;                   // the study's points now, by number
  std::map<std::string, std::int64_t> point_of_run;  // every number it ever gave
  std::int64_t next_point = 0, next_cell = 0;        // the first numbers never given
};

class Reader {
 public:
  // Throws NotFound when the file is missing (it is never created),
  // SchemaError when it is not a fracmap database or is too new.
  explicit Reader(const std::string& path);
  // Opened immutable: the folder is read-only (open_read_only).
  bool immutable() const { return db_.immutable(); }

  // Totals and per-study counts, from one snapshot.
  StatusReport status();
  std::vector<std::string> runs_with_status(RunStatus s);
  // The subset of run_ids whose status is done, in the order given.
  std::vector<std::string> done_among(const std::vector<std::string>& run_ids);
  std::optional<RunStatus> run_status(const std::string& run_id);

  // Empty for a study not in the database.
  StudyNumbering numbering(const std::string& study);
  // For each scene, the number of the study's cell it belongs to (the scene
  // without its seed); nullopt where the cell is new.
  std::vector<std::optional<std::int64_t>> cells_of_scenes(const std::string& study,
                                                           const std::vector<std::string>& scenes);

  Connection& connection() { return db_; }

 private:
  Connection db_;
};

}  // namespace fracmap::db
