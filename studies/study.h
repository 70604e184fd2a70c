#pragma once
// Study files: a base scene, a fidelity, seeds and a matrix of axes,
// expanded into an ordered run list of fully resolved scenes. The format is
// documented in studies/README.md; in short:
//
//   [study]    name, scene (preset or path relative to this file),
//              fidelity, seeds, description
//   [overrides] any scene key (aliases allowed), applied to every point
//   [axes]     key = [values] | linked = [{k = v, ...}, ...]
//              | key = {linspace = [a, b, n]} | {logspace = [a, b, n]}
//   [[linked]] keys = [...], values = [[...], ...]    (general linked axis)
//   [[points]] extra points, each a table of keys
//   [[exclude]] product points to drop: a table of keys to match
//
// Order: the product of the axes in file order, the last varying fastest,
// minus exclusions; then the extra points in file order; each point is run
// for every seed, the seed varying fastest. A cell is a point without its
// seed: the runs of one cell differ only in the packing.
//
// A file without any study table ([study], [axes], ...) is read as a scene
// file and expands to one point.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.h"
#include "studies/diagnostics.h"

namespace fracmap::study {

// The value an axis (or an extra point's key) takes at a point, as written.
// The most runs a study may have (its expansion, and seeds added later).
inline constexpr std::size_t kMaxStudyRuns = 100'000;

struct AxisValue {
  std::string axis;   // "theta_deg", "stress_MPa"
  std::string label;  // "30", "sigma_H=13 sigma_h=3"
  std::string json;   // 30, {"sigma_H":13,"sigma_h":3}
};

struct StudyPoint {
  std::size_t index = 0;          // point number: position in the run list until the
                                  // runner gives the database's (docs/decisions/0019)
  std::size_t cell = 0;           // cell number: the point without its seed, likewise
  std::vector<AxisValue> values;  // product point: one per axis; extra point: its keys
  bool extra = false;             // from [[points]]
  std::uint64_t seed = 0;
  engine::Scene scene;            // fully resolved, SI
  std::string canonical_json;     // studies/canonical.h
  std::string run_id;
};

enum class InputKind { study, scene };

struct Study {
  InputKind kind = InputKind::study;
  std::string file;
  std::string name;
  std::string description;
  std::string scene_ref;   // preset name or scene file path as written
  std::string fidelity;
  std::vector<std::string> axes;    // axis names, in expansion order
  std::vector<std::uint64_t> seeds;
  std::vector<StudyPoint> points;   // the run list
  std::string source_text;          // the file verbatim, for provenance
  std::string scene_text;           // the scene file `scene` names, verbatim; empty: a preset
};

// The point of the same cell at another seed: the scene with only the seed
// changed, its canonical JSON and run id (index and cell stay as in `p`).
StudyPoint with_seed(const StudyPoint& p, std::uint64_t seed, std::string_view fidelity);

// Loads, validates and expands a study (or scene) file; throws InputError
// with every problem found. A non-empty `fidelity` replaces the file's
// fidelity (`fracmap run --fidelity NAME`); an unknown name is an InputError.
Study load_study(const std::filesystem::path& file, std::string_view fidelity = {});

// The same from text; relative scene paths resolve against base_dir.
Study load_study_text(std::string_view text, std::string_view file_name,
                      const std::filesystem::path& base_dir, std::string_view fidelity = {});

}  // namespace fracmap::study
