// `fracmap export [--db PATH] --csv DIR`: runs, outcomes and events as CSV.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/export.h"

namespace fracmap::cli {

void add_export(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    std::string csv_dir;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export", "Export runs, outcomes and events as CSV files");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_option("--csv", args->csv_dir, "Directory for runs.csv, outcomes.csv, events.csv")
      ->required();
  cmd->callback([args, &outcome] {
    with_db_errors([&] {
      for (const std::string& f : db::export_csv(args->db, args->csv_dir)) {
        fmt::print("wrote {}\n", f);
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
