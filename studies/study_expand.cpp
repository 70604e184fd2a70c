#include "studies/study_parts.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "studies/canonical.h"

namespace fracmap::study::detail {

void check_axis_conflicts(const StudyParts& p, Diagnostics& d) {
  const std::vector<std::int64_t>& seeds = p.seeds;
  const Location& seeds_at = p.seeds_at;
  std::map<std::string, std::string> owner;  // field path -> axis name
  for (const Axis& axis : p.axes) {
    std::set<std::string> mine;
    for (const AxisEntry& entry : axis.entries) {
      for (const Assignment& a : entry.layer.sets) mine.insert(a.ref.path());
    }
    for (const std::string& path : mine) {
      auto [it, inserted] = owner.emplace(path, axis.name);
      if (!inserted) {
        d.error(axis.at, fmt::format("axis '{}' moves {}, which axis '{}' already moves",
                                      axis.name, path, it->second));
      }
      if (path == "specimen.seed" && !seeds.empty()) {
        d.error(axis.at, fmt::format("axis '{}' moves the seed; use [study] seeds (at {}:{}) "
                                      "instead",
                                      axis.name, seeds_at.line, seeds_at.column));
      }
    }
  }
  for (const Assignment& a : p.overrides.sets) {
    auto it = owner.find(a.ref.path());
    if (it != owner.end()) {
      d.error(a.where, fmt::format("override '{}' sets {}, which axis '{}' moves", a.written,
                                    a.ref.path(), it->second));
    }
    if (a.ref.path() == "specimen.seed" && !seeds.empty()) {
      d.error(a.where, "the seed is set by [study] seeds; remove this override");
    }
  }
}

void expand_study(Study& s, StudyParts& parts, Diagnostics& d) {
  const std::vector<std::int64_t>& seeds = parts.seeds;
  const std::vector<Location>& seed_at = parts.seed_at;
  const Fidelity& fidelity = *find_fidelity(s.fidelity);
  std::size_t total = 1;
  for (const Axis& axis : parts.axes) {
    s.axes.push_back(axis.name);
    if (axis.entries.empty()) return;
    if (total > kMaxPoints / axis.entries.size()) {
      d.error(axis.at, fmt::format("the study expands to more than {} points", kMaxPoints));
      return;
    }
    total *= axis.entries.size();
  }
  if (total * std::max<std::size_t>(seeds.size(), 1) > kMaxPoints) {
    d.error(parts.study_at, fmt::format("the study expands to more than {} runs", kMaxPoints));
    return;
  }
  std::vector<std::optional<SceneLayer>> seed_layers;
  const FieldRef seed_ref{find_field("specimen.seed"), std::nullopt};
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    SceneLayer layer;
    layer.sets.push_back(Assignment{seed_ref, Value{seeds[i]}, seed_at[i], "seeds"});
    seed_layers.emplace_back(std::move(layer));
  }
  if (seed_layers.empty()) seed_layers.emplace_back(std::nullopt);

  bool resolve_failed = false;
  // Cells by the run id of the scene at seed 0: points that differ only in
  // the seed (the seeds list, or an axis or extra point moving it) share one.
  std::map<std::string, std::size_t> cell_of;
  auto add_point = [&](std::vector<const SceneLayer*> layers, std::vector<AxisValue> values,
                       bool extra, bool check_exclusions) {
    for (const auto& seed_layer : seed_layers) {
      std::vector<const SceneLayer*> all = layers;
      if (seed_layer) all.push_back(&*seed_layer);
      const std::size_t before = d.size();
      engine::Scene scene = detail::resolve_scene(parts.scene, fidelity, all, d);
      if (d.size() != before) {
        resolve_failed = true;
        continue;
      }
      if (check_exclusions) {
        bool excluded = false;
        for (PointSpec& ex : parts.excludes) {
          const bool hit = std::all_of(ex.layer.sets.begin(), ex.layer.sets.end(),
                                       [&](const Assignment& a) {
                                         return detail::value_matches(scene, a);
                                       });
          if (hit) {
            ++ex.matches;
            excluded = true;
          }
        }
        if (excluded) continue;
      }
      StudyPoint p;
      p.index = s.points.size();
      engine::Scene seedless = scene;
      seedless.specimen.seed = 0;
      p.cell = cell_of.emplace(run_id(canonical_json(seedless, s.fidelity)), cell_of.size())
                   .first->second;
      p.values = values;
      p.extra = extra;
      p.seed = scene.specimen.seed;
      p.canonical_json = canonical_json(scene, s.fidelity);
      p.run_id = run_id(p.canonical_json);
      p.scene = std::move(scene);
      s.points.push_back(std::move(p));
    }
  };

  std::vector<std::size_t> idx(parts.axes.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    // Decode n with the last axis varying fastest.
    std::size_t rest = n;
    for (std::size_t a = parts.axes.size(); a-- > 0;) {
      idx[a] = rest % parts.axes[a].entries.size();
      rest /= parts.axes[a].entries.size();
    }
    std::vector<const SceneLayer*> layers{&parts.overrides};
    std::vector<AxisValue> values;
    for (std::size_t a = 0; a < parts.axes.size(); ++a) {
      layers.push_back(&parts.axes[a].entries[idx[a]].layer);
      values.push_back(parts.axes[a].entries[idx[a]].shown);
    }
    add_point(std::move(layers), std::move(values), false, true);
  }
  for (const PointSpec& ex : parts.excludes) {
    if (ex.matches == 0 && !resolve_failed) {
      d.error(ex.at, "this exclusion matches no point of the product");
    }
  }
  const std::size_t product_points = s.points.size();
  std::vector<std::size_t> extra_start;
  for (const PointSpec& p : parts.points) {
    extra_start.push_back(s.points.size());
    add_point({&parts.overrides, &p.layer}, p.shown, true, false);
  }
  if (resolve_failed) return;  // duplicates would only echo those errors
  if (s.points.empty()) {
    // Every product point excluded and no extra point: nothing to run.
    d.error(parts.excludes.empty() ? parts.study_at : parts.excludes.front().at,
             "the study has no points: its exclusions remove every point of the product; "
             "drop an [[exclude]] table or add [[points]]");
    return;
  }
  // The same scene twice would be one run listed twice.
  std::map<std::string, std::size_t> by_id;
  for (const StudyPoint& p : s.points) {
    auto [it, inserted] = by_id.emplace(p.run_id, p.index);
    if (inserted) continue;
    Location at = parts.study_at;
    if (p.index >= product_points) {
      const auto k = static_cast<std::size_t>(
          std::upper_bound(extra_start.begin(), extra_start.end(), p.index) -
          extra_start.begin() - 1);
      at = parts.points[k].at;
    }
    d.error(at, fmt::format("point {} resolves to the same scene as point {} (run {})", p.index,
                             it->second, p.run_id));
  }
}

}  // namespace fracmap::study::detail
