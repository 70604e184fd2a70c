#pragma once
// What built this binary: reported by `fracmap --version` and stored as the
// provenance of every run.
#include <string>
#include <utility>
#include <vector>

namespace fracmap::study {

struct BuildInfo {
  std::string version;        // fracmap release, e.g. "0.1.0"
  std::string model_version;  // physics version, part of every run id
  std::string git_commit;     // short hash, "-dirty" when built from a modified tree
  std::string compiler;       // e.g. "GCC 12.2.0"
  std::string build_type;     // CMake build type
  std::vector<std::pair<std::string, std::string>> libraries;  // name, version
};

// Libraries known to the study module (Eigen, TBB, fmt, toml++); other
// modules append their own (SQLite, CLI11, cairo).
BuildInfo build_info();

}  // namespace fracmap::study
