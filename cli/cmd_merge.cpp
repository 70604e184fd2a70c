// `fracmap merge SHARD.db... --db MAIN.db`: done runs of shard databases
// (one per cluster task) into the main database (db/merge.h). Exit 1 when a
// shard is refused; the others are merged all the same.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/merge.h"
#include "studies/build_info.h"

namespace fracmap::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> shards;
  std::string db = "fracmap.db";
};

int merge_command(const MergeArgs& a) {
  db::MergeSummary r;
  with_db_errors([&] { r = db::merge_shards(a.db, a.shards, study::build_info().model_version); });
  for (const db::ShardMerge& s : r.shards) {
    if (s.refused) {
      fmt::print(stderr, "refused: {}: {}\n", s.shard, s.reason);
      continue;
    }
    std::string line = fmt::format("{}: {} merged, {} skipped (already in {}), {} not done (left)",
                                   s.shard, s.merged, s.skipped, a.db, s.not_done);
    if (!s.studies.empty()) line += fmt::format("; studies added: {}", fmt::join(s.studies, ", "));
    fmt::print("{}\n", line);
  }
  fmt::print("merge into {}: {} run(s) merged, {} skipped, {} of {} shard(s) refused\n", a.db,
             r.merged(), r.skipped(), r.refused(), r.shards.size());
  return r.refused() > 0 ? kExitRuntime : kExitOk;
}

}  // namespace

void add_merge(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Merge the done runs of shard databases (e.g. one per SLURM task) into the main database");
  cmd->footer(
      "By run id, one transaction per shard: a run done in the shard and not in MAIN is copied\n"
      "with all its rows; a run done in both with the same results is skipped, so merging a\n"
      "shard twice changes nothing. A shard is refused whole (exit 1) when it is not a fracmap\n"
      "database, has another schema or model version, or has a done run whose results differ\n"
      "from MAIN's. Runs not done in a shard are left; studies MAIN lacks are added.");
  cmd->add_option("SHARD", args->shards, "Shard databases")->required();
  cmd->add_option("--db", args->db, "Main database (created when absent)")->capture_default_str();
  cmd->callback([args, &outcome] { outcome.exit_code = merge_command(*args); });
}

}  // namespace fracmap::cli
