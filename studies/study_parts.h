#pragma once
// Internal to fracmap::study: a study's parts as the reader collects them
// (base scene, overrides, axes, extra points, exclusions, seeds) and the
// expansion of the parts into points: the product of the axes, less the
// exclusions, plus the extra points, each once per seed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "studies/scene_layers.h"
#include "studies/study.h"

namespace fracmap::study::detail {

// The most points (and runs) a study may expand to.
inline constexpr std::size_t kMaxPoints = kMaxStudyRuns;

struct AxisEntry {
  AxisValue shown;
  SceneLayer layer;
  Location at;
};

struct Axis {
  std::string name;
  Location at;
  std::vector<AxisEntry> entries;
};

// An extra point or an exclusion.
struct PointSpec {
  SceneLayer layer;
  std::vector<AxisValue> shown;
  Location at;
  std::size_t matches = 0;  // exclusions: product points removed
};

struct StudyParts {
  SceneSource scene;                 // the base scene
  SceneLayer overrides;
  std::vector<Axis> axes;            // in file order
  std::vector<PointSpec> points;     // [[points]]
  std::vector<PointSpec> excludes;   // [[exclude]]
  std::vector<std::int64_t> seeds;   // [study] seeds, with where each was written
  std::vector<Location> seed_at;
  Location seeds_at;                 // the seeds key (line 0: not given)
  Location study_at;                 // the [study] table
};

// Each field may move with one axis only, and not also be fixed by an override.
void check_axis_conflicts(const StudyParts& p, Diagnostics& d);

// Fills s.axes and s.points; errors (too many points, an exclusion that
// matches nothing, two points with one scene) go to d.
void expand_study(Study& s, StudyParts& parts, Diagnostics& d);

}  // namespace fracmap::study::detail
