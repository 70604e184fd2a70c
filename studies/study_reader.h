#pragma once
// Internal to fracmap::study: the study file reader. study.cpp reads the
// [study] table, the scene it names and the overrides; study_axes.cpp the
// axes, linked axes, extra points and exclusions; study_parts.h expands
// what they collected into points.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "studies/scene_layers.h"
#include "studies/study.h"
#include "studies/study_parts.h"

namespace fracmap::study::detail {

// The most values one range axis may give (its count).
inline constexpr std::int64_t kMaxRangeCount = 10'000;

struct Entry {
  std::string name;
  const toml::key* key;
  const toml::node* node;
};

// Dotted keys under a section (confinement.sigma_H = 3 in TOML is a nested
// table) come back as one name.
void flatten(const toml::table& t, const std::string& prefix, std::vector<Entry>& out);

// "unknown WHAT 'KEY'[WHERE] (did you mean ...?); valid: ..."
std::string unknown_message(std::string_view what, std::string_view key,
                            std::span<const std::string_view> valid, std::string_view where = "");

// A unit suffix on a group name (stress_MPa): the unit its members' plain
// numbers are in. The longest matching suffix wins (visc_mPa_s is mPa_s).
const UnitSpelling* group_unit(std::string_view name);

class StudyReader {
 public:
  StudyReader(std::string_view file, std::filesystem::path base_dir, Diagnostics& d,
              std::string_view fidelity_override = {})
      : file_(file), base_dir_(std::move(base_dir)), d_(d), fidelity_override_(fidelity_override) {}

  Study read(const toml::table& root, std::string_view text);

 private:
  std::optional<Assignment> read_one(const Entry& e, const UnitSpelling* default_unit,
                                     std::string_view group);
  void read_table(const toml::table& t, const UnitSpelling* default_unit, std::string_view group,
                  bool allow_groups, SceneLayer& layer, std::vector<AxisValue>* shown);
  void read_study_table(const toml::node& node, const Location& at, Study& s);
  void read_scene_ref(const toml::node& node);
  void read_axes(const toml::node& node);
  void read_axis(const Entry& e);
  void read_range_axis(const Entry& e, const toml::table& spec);
  void read_linked(const toml::node& node);
  void read_points(const toml::node& node, std::string_view what, std::vector<PointSpec>& out);
  void read_overrides(const toml::node& node);

  std::string file_;
  std::filesystem::path base_dir_;
  Diagnostics& d_;
  bool have_scene_ = false;
  std::string scene_text_;  // keeps a scene file's text alive while parsing
  bool name_given_ = false; // [study] name was set (else the file's stem names it)
  std::optional<toml::table> scene_root_;
  StudyParts parts_;  // what the file says, for expand_study
  std::string fidelity_override_;  // non-empty: replaces the file's fidelity
};

}  // namespace fracmap::study::detail
