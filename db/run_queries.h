#pragma once
// Read-only look-ups the runner and `expand --db` need, on a Reader's
// connection: the status of many runs at once, and the measured cost of the
// runs already done (for ordering and the ETA).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/records.h"

namespace fracmap::db {

// Status of each run id, in the order given; nullopt: not in the database.
std::vector<std::optional<RunStatus>> statuses_of(Reader& reader,
                                                  const std::vector<std::string>& run_ids);

// What a finished run cost.
struct MeasuredCost {
  std::string run_id;
  double wall_s = 0.0;
  std::int64_t steps = 0;
  std::int64_t particles = 0;
  int threads = 1;
};

// Every `done` run with a positive wall time, step and particle count.
std::vector<MeasuredCost> measured_costs(Reader& reader);

}  // namespace fracmap::db
