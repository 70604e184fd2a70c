// `fracmap export [--db PATH] --csv DIR`: runs, run results, outcomes, events, the map (every
// axis a column) and the cells as CSV.
// `fracmap export [--db PATH] --vtk DIR --run ID`: one run for ParaView (report/vtk.h).
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/export.h"
#include "report/report.h"
#include "report/vtk.h"

namespace fracmap::cli {

void add_export(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    std::string csv_dir;
    std::string vtk_dir, run_id;  // --vtk DIR --run ID (report/vtk.h)
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export", "Export runs, run results, outcomes, events, the map and its cells as CSV, or one run as VTK files");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  cmd->add_option("--csv", args->csv_dir, "Directory for runs.csv, run_results.csv, outcomes.csv, events.csv, map.csv (a column per study axis) and cells.csv (class counts per cell)");
  auto* vtk = cmd->add_option("--vtk", args->vtk_dir,
                              "Directory for one run's VTK files (particles, bonds, fluid, cracks)");
  cmd->add_option("--run", args->run_id, "Run id for --vtk")->needs(vtk);
  cmd->callback([args, &outcome] {
    if (args->csv_dir.empty() && args->vtk_dir.empty()) {
      throw UsageError("export needs --csv DIR or --vtk DIR --run ID");
    }
    if (!args->vtk_dir.empty() && args->run_id.empty()) throw UsageError("--vtk needs --run ID");
    with_db_errors([&] {
      if (!args->csv_dir.empty()) {
        for (const std::string& f : db::export_csv(args->db, args->csv_dir)) {
          fmt::print("wrote {}\n", f);
        }
      }
      if (!args->vtk_dir.empty()) {
        try {
          for (const std::string& f : report::export_vtk(args->db, args->run_id, args->vtk_dir)) {
            fmt::print("wrote {}\n", f);
          }
        } catch (const report::ReportError& e) {
          throw UsageError(e.what());
        }
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
