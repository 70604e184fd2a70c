#include "db/run_queries.h"

#include "db/json_text.h"
#include "db/sqlite.h"

namespace fracmap::db {

std::vector<std::optional<RunStatus>> statuses_of(Reader& reader,
                                                  const std::vector<std::string>& run_ids) {
  // The ids travel as one JSON array: a single statement, no temp table.
  std::string array = "[";
  for (std::size_t i = 0; i < run_ids.size(); ++i) {
    if (i) array += ",";
    array += json_quote(run_ids[i]);
  }
  array += "]";
  Statement q(reader.connection(),
              "SELECT j.key, r.status FROM json_each(?1) j JOIN runs r ON r.run_id = j.value");
  q.bind(1, array);
  std::vector<std::optional<RunStatus>> out(run_ids.size());
  while (q.step()) {
    const auto k = static_cast<std::size_t>(q.column_int(0));
    if (k < out.size()) out[k] = parse_run_status(q.column_text(1));
  }
  return out;
}

std::vector<MeasuredCost> measured_costs(Reader& reader) {
  Statement q(reader.connection(),
              "SELECT run_id, wall_s, steps, particles, COALESCE(threads, 1) FROM runs "
              "WHERE status = 'done' AND wall_s > 0 AND steps > 0 AND particles > 0 "
              "ORDER BY run_id");
  std::vector<MeasuredCost> out;
  while (q.step()) {
    out.push_back({q.column_text(0), q.column_double(1), q.column_int(2), q.column_int(3),
                   static_cast<int>(q.column_int(4))});
  }
  return out;
}

}  // namespace fracmap::db
