#pragma once
// `fracmap merge`: done runs of shard databases (one per cluster task) into
// the main database, by run id.
//
// Each shard is one transaction on the main database: its runs are merged
// whole or not at all. A run done in the shard and not done in the main
// database is copied with every row it owns (run_results, outcomes, cracks,
// events, timeseries, snapshots) and its provenance; a run done in both
// with the same results is skipped, so merging a shard twice changes
// nothing. A shard is refused, nothing of it merged, when it is not a
// fracmap database, has another schema version, holds done runs of another
// model version, or holds a done run whose results differ from the main
// database's for the same run id (results: the rows above and the run's
// steps, particles and simulated time; provenance such as host and wall
// time may differ). Studies the main database lacks are copied with their
// points (their other runs pending); a study it has keeps its points.
#include <cstddef>
#include <string>
#include <vector>

namespace fracmap::db {

struct ShardMerge {
  std::string shard;
  bool refused = false;
  std::string reason;                 // refused: why
  std::size_t merged = 0;             // runs copied now
  std::size_t skipped = 0;            // done in both, same results
  std::size_t not_done = 0;           // pending / failed / interrupted in the shard: left
  std::vector<std::string> studies;   // studies copied now
  std::vector<std::string> conflicts; // run ids whose results differ (refused)
};

struct MergeSummary {
  std::vector<ShardMerge> shards;     // in the order given
  std::size_t merged() const;
  std::size_t skipped() const;
  std::size_t refused() const;        // shards
};

// Merges `shards` into `main_db` (created when absent). `model_version` is
// the only model version accepted for done runs. Throws SchemaError / Error
// when the main database itself cannot be used; a bad shard is refused in
// its ShardMerge instead.
MergeSummary merge_shards(const std::string& main_db, const std::vector<std::string>& shards,
                          const std::string& model_version);

}  // namespace fracmap::db
