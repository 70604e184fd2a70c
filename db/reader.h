#pragma once
// Read-only access for status, query and report. Each Reader holds its own
// SQLITE_OPEN_READONLY connection; in WAL mode it reads a consistent
// snapshot while the writer commits. Not shared between threads.
#include <array>
#include <cstdint>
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

  Connection& connection() { return db_; }

 private:
  Connection db_;
};

}  // namespace fracmap::db
