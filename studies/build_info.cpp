#include "studies/build_info.h"

#include <Eigen/Core>
#include <fmt/format.h>
#include <oneapi/tbb/version.h>
#include <toml++/toml.h>

#include "fracmap_git_commit.h"

namespace fracmap::study {

namespace {
std::string compiler_name() {
#if defined(__clang__)
  return fmt::format("Clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("GCC {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}
}  // namespace

BuildInfo build_info() {
  BuildInfo b;
  b.version = FRACMAP_VERSION;
  b.model_version = FRACMAP_MODEL_VERSION;
  b.git_commit = FRACMAP_GIT_COMMIT;
  b.compiler = compiler_name();
  b.build_type = FRACMAP_BUILD_TYPE;
  b.libraries.emplace_back("Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                                                EIGEN_MINOR_VERSION));
  b.libraries.emplace_back("oneTBB", fmt::format("{} (runtime {})", TBB_VERSION_STRING,
                                                 TBB_runtime_version()));
  b.libraries.emplace_back("fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000,
                                              FMT_VERSION / 100 % 100, FMT_VERSION % 100));
  b.libraries.emplace_back("toml++", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR,
                                                 TOML_LIB_PATCH));
  return b;
}

}  // namespace fracmap::study
