// `fracmap export [--db PATH] --csv DIR [--study NAME]`: the database as CSV
// (db/export.h lists the files).
// `fracmap export [--db PATH] --vtk DIR --run ID`: one run for ParaView, VTK
// XML pieces and a .pvd collection in injection seconds (db/vtk_export.h).
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "db/export.h"
#include "db/snapshot_payload.h"
#include "db/vtk_export.h"

namespace fracmap::cli {

void add_export(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    std::string csv_dir, study;
    std::string vtk_dir, run_id;  // --vtk DIR --run ID
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Export the database (or one study) as CSV, or one run as VTK files for ParaView");
  cmd->add_option("--db", args->db, "Database file")->capture_default_str();
  auto* csv = cmd->add_option(
      "--csv", args->csv_dir,
      "Directory for runs.csv, run_results.csv, outcomes.csv, points.csv (a column per study "
      "axis, per key for an axis of tables), map.csv (likewise), cells.csv (class counts per cell, a column per axis but the "
      "seed), timeseries.csv, cracks.csv, events.csv, and field_results.csv, "
      "field_magnitudes.csv, field_runs.csv when the runs have field results");
  cmd->add_option("--study", args->study, "With --csv: only this study's points and their runs")
      ->needs(csv);
  auto* vtk = cmd->add_option(
      "--vtk", args->vtk_dir,
      "Directory for one run's VTK XML files: run.pvd (the collection, each snapshot at its "
      "injection time in s; when the run stored snapshots), per snapshot NNNN particles_NNNN.vtp, "
      "bonds_NNNN.vtp (when the snapshot stored bonds), fluid_NNNN.vtp and cracks_NNNN.vtp (the "
      "cracks up to its time), and cracks.vtp (every crack)");
  cmd->add_option("--run", args->run_id, "Run id for --vtk")->needs(vtk);
  cmd->callback([args, &outcome] {
    if (args->csv_dir.empty() && args->vtk_dir.empty()) {
      throw UsageError("export needs --csv DIR or --vtk DIR --run ID");
    }
    if (!args->vtk_dir.empty() && args->run_id.empty()) throw UsageError("--vtk needs --run ID");
    with_db_errors([&] {
      try {
        if (!args->csv_dir.empty()) {
          for (const std::string& f : db::export_csv(args->db, args->csv_dir, args->study)) {
            fmt::print("wrote {}\n", f);
          }
        }
        if (!args->vtk_dir.empty()) {
          for (const std::string& f : db::export_vtk(args->db, args->run_id, args->vtk_dir)) {
            fmt::print("wrote {}\n", f);
          }
        }
      } catch (const db::ExportError& e) {
        throw UsageError(e.what());
      } catch (const db::SnapshotError& e) {
        throw UsageError(fmt::format("run '{}': {}", args->run_id, e.what()));
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
