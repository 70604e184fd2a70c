// `fracmap validate FILE`: loads a study or scene file, validates every key
// and expands the matrix, running nothing. Problems are thrown as
// study::InputError; main prints each on its own line and exits 2.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/commands.h"
#include "studies/scene_schema.h"
#include "studies/study.h"

namespace fracmap::cli {

namespace {

void print_summary(const study::Study& s) {
  const engine::Scene& first = s.points.front().scene;
  const double disks = study::estimated_particle_count(first);
  if (s.kind == study::InputKind::scene) {
    fmt::print("OK scene {} ({}): {}, fidelity {}, ~{:.0f} disks, run {}\n", s.name, s.file,
               s.scene_ref.empty() ? std::string("engine defaults") : "preset " + s.scene_ref,
               s.fidelity, disks, s.points.front().run_id);
    return;
  }
  fmt::print("OK study {} ({})\n", s.name, s.file);
  fmt::print("  scene     {}, fidelity {} (~{:.0f} disks, r_min {:.3g} mm)\n", s.scene_ref,
             s.fidelity, disks, first.specimen.radius_min * 1e3);
  std::string axes;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    std::vector<std::string> labels;
    for (const auto& p : s.points) {
      if (p.extra || a >= p.values.size()) continue;
      if (std::find(labels.begin(), labels.end(), p.values[a].label) == labels.end()) {
        labels.push_back(p.values[a].label);
      }
    }
    axes += fmt::format("{}{} ({})", axes.empty() ? "" : " x ", s.axes[a], labels.size());
  }
  fmt::print("  axes      {}\n", axes.empty() ? std::string("none") : axes);
  const auto extra = static_cast<std::size_t>(
      std::count_if(s.points.begin(), s.points.end(), [](const auto& p) { return p.extra; }));
  fmt::print("  runs      {} ({} from the product, {} extra; seeds {})\n", s.points.size(),
             s.points.size() - extra, extra, fmt::join(s.seeds, ", "));
}

}  // namespace

void add_validate(CLI::App& app, Outcome& outcome) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd =
      app.add_subcommand("validate", "Check a study or scene file and expand it; runs nothing");
  cmd->add_option("FILE", *file, "Study or scene file (TOML)")->required();
  cmd->callback([file, &outcome] {
    const study::Study s = study::load_study(*file);
    print_summary(s);
    outcome.exit_code = kExitOk;
  });
}

}  // namespace fracmap::cli
