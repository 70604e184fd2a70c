// `fracmap report [--db PATH] [--study NAME] [-o DIR]`: rebuilds the HTML
// report (inline SVG, PNG copies) from the database alone, read-only.
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "report/report.h"

namespace fracmap::cli {

void add_report(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    std::string study;
    std::string out;
    double T0 = 0.0, net_pressure = 1.0, blanton_b = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Rebuild the HTML report (interaction map, run figures, tables) from the database");
  cmd->add_option("--db", args->db, "Database file (opened read-only)")->capture_default_str();
  cmd->add_option("--study", args->study, "Study to report (default: every study)");
  cmd->add_option("-o,--output", args->out,
                  "Output folder (default: <db folder>/<db name>-report[/<study>])");
  auto* t0 = cmd->add_option("--T0", args->T0,
                             "Rock tensile strength for the criteria, MPa (default: the "
                             "calibrated set's measured T)")
                 ->check(CLI::PositiveNumber);
  auto* pnet = cmd->add_option("--net-pressure", args->net_pressure,
                               "Fluid net pressure p - sigma_h at the pre-fracture for the "
                               "Warpinski-Teufel lines, MPa")
                   ->capture_default_str()
                   ->check(CLI::NonNegativeNumber);
  auto* b = cmd->add_option("--blanton-b", args->blanton_b,
                            "Blanton's interface parameter b (default 1/(2 mu_f))")
                ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &outcome, t0, pnet, b] {
    report::ReportOptions o;
    o.db_path = args->db;
    if (!args->study.empty()) o.study = args->study;
    o.out_dir = args->out;
    if (t0->count() > 0) o.criteria.T0_MPa = args->T0;
    if (pnet->count() > 0) o.criteria.net_pressure_MPa = args->net_pressure;
    if (b->count() > 0) o.criteria.blanton_b = args->blanton_b;
    with_db_errors([&] {
      try {
        report::ReportSummary s = report::build_report(o);
        fmt::print("wrote {} ({} studies, {} map symbols, {} figures)\n", s.index_html,
                   s.studies.size(), s.map_symbols, s.figures);
      } catch (const report::ReportError& e) {
        throw UsageError(e.what());
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
