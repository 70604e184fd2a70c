// `fracmap compare STUDY_A STUDY_B [--db PATH] [--json] [--figure FILE.svg|.png]`:
// which cells changed class between two studies or fidelities
// (report/compare.h), read-only.
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/db_errors.h"
#include "report/compare.h"
#include "report/report.h"
#include "studies/canonical.h"

namespace fracmap::cli {

namespace {

std::string side_text(const report::CellSide& s) {
  if (s.cls.empty()) return fmt::format("- ({} runs)", s.runs);
  if (s.cls == "tie") return fmt::format("tie ({} runs)", s.runs);
  return fmt::format("{} {:.0f}% of {}", s.cls, 100.0 * s.agreement, s.classified);
}

void print_table(const report::Comparison& c) {
  fmt::print("{:>6} {:>6} {:>6} {:>5} {:>5} {:>2}  {:<24} {:<24} {}\n", "θ", "σH", "σh", "α", "β",
             "pf", c.a, c.b, "axes");
  for (const report::CellChange& k : c.cells) {
    fmt::print("{:>6g} {:>6g} {:>6g} {:>5g} {:>5g} {:>2}  {:<24} {:<24} {}{}\n", k.theta_deg,
               k.sigma_H_MPa, k.sigma_h_MPa, k.alpha, k.beta, k.prefracture, side_text(k.a),
               side_text(k.b), k.axes, k.changed() ? (k.axes.empty() ? "changed" : "  changed") : "");
  }
  fmt::print("{} cells in both, {} with a class on both sides: {} changed class; {} only in {}, "
             "{} only in {}\n",
             c.cells.size(), c.compared(), c.changed(), c.only_a, c.a, c.only_b, c.b);
}

std::string side_json(const report::CellSide& s) {
  return fmt::format("{{\"class\":{},\"agreement\":{},\"runs\":{},\"classified\":{}}}",
                     s.cls.empty() ? std::string("null") : study::json_quote(s.cls),
                     s.classified > 0 ? fmt::format("{}", s.agreement) : std::string("null"), s.runs,
                     s.classified);
}

void print_json(const report::Comparison& c) {
  fmt::print("{{\"a\":{},\"b\":{},\"changed\":{},\"compared\":{},\"only_a\":{},\"only_b\":{},"
             "\"cells\":[\n",
             study::json_quote(c.a), study::json_quote(c.b), c.changed(), c.compared(), c.only_a,
             c.only_b);
  for (std::size_t i = 0; i < c.cells.size(); ++i) {
    const report::CellChange& k = c.cells[i];
    fmt::print("{{\"theta_deg\":{},\"sigma_H_MPa\":{},\"sigma_h_MPa\":{},\"alpha\":{},\"beta\":{},"
               "\"prefracture\":{},\"axes\":{},\"a\":{},\"b\":{},\"changed\":{}}}{}\n",
               k.theta_deg, k.sigma_H_MPa, k.sigma_h_MPa, k.alpha, k.beta, k.prefracture,
               study::json_quote(k.axes), side_json(k.a), side_json(k.b),
               k.changed() ? "true" : "false", i + 1 == c.cells.size() ? "" : ",");
  }
  fmt::print("]}}\n");
}

}  // namespace

void add_compare(CLI::App& app, Outcome& outcome) {
  struct Args {
    std::string db = "fracmap.db";
    std::string a, b, figure;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Which cells changed class between two studies (or a study at two fidelities)");
  cmd->add_option("STUDY_A", args->a, "First study (e.g. zhou2008)")->required();
  cmd->add_option("STUDY_B", args->b, "Second study (e.g. zhou2008@standard)")->required();
  cmd->add_option("--db", args->db, "Database file (opened read-only)")->capture_default_str();
  cmd->add_flag("--json", args->json, "JSON instead of a table");
  cmd->add_option("--figure", args->figure,
                  "Also draw the difference map to this file (.svg or .png)");
  cmd->callback([args, &outcome] {
    if (!args->figure.empty() && !args->figure.ends_with(".svg") && !args->figure.ends_with(".png")) {
      throw UsageError(fmt::format("--figure {}: the name must end in .svg or .png", args->figure));
    }
    with_db_errors([&] {
      try {
        report::ReportData data(args->db);
        const report::Comparison c = report::compare_studies(data, args->a, args->b);
        if (args->json) {
          print_json(c);
        } else {
          print_table(c);
        }
        if (!args->figure.empty()) {
          report::Drawing d = report::difference_figure(c);
          if (args->figure.ends_with(".png")) {
            report::write_png(d, args->figure);
          } else {
            std::FILE* f = std::fopen(args->figure.c_str(), "wb");
            if (f == nullptr) throw std::runtime_error(fmt::format("cannot write '{}'", args->figure));
            const std::string svg = report::to_svg(d, "difference", "difference map");
            const bool ok = std::fwrite(svg.data(), 1, svg.size(), f) == svg.size();
            if (std::fclose(f) != 0 || !ok) {
              throw std::runtime_error(fmt::format("cannot write '{}'", args->figure));
            }
          }
        }
      } catch (const report::ReportError& e) {
        throw UsageError(e.what());
      }
    });
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
