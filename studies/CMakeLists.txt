set(GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/fracmap_git_commit.h)
add_custom_target(fracmap_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${GIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${GIT_HEADER}
  COMMENT "" VERBATIM)

add_library(fracmap_study
  build_info.cpp
  canonical.cpp
  keys.cpp
  presets.cpp
  scene_checks.cpp
  scene_file.cpp
  scene_layers.cpp
  scene_schema.cpp
  specimen_cache.cpp
  study.cpp
  study_axes.cpp
  study_expand.cpp
  toml_read.cpp
  toml_scan.cpp
  units.cpp
)
add_library(fracmap::study ALIAS fracmap_study)
add_dependencies(fracmap_study fracmap_git_commit)
target_include_directories(fracmap_study PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(fracmap_study PRIVATE
  FRACMAP_VERSION="${PROJECT_VERSION}"
  FRACMAP_MODEL_VERSION="${FRACMAP_MODEL_VERSION}"
  FRACMAP_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(fracmap_study PUBLIC fracmap::engine tomlplusplus::tomlplusplus fmt::fmt TBB::tbb)
fracmap_set_warnings(fracmap_study)

# The runner is the part of studies/ that writes through db/ (and schedules
# runs); a library of its own keeps the readers, the schema and the
# expansion (fracmap::study: the fuzz harness, the study tests) free of
# SQLite. Edges: runner -> study -> engine, runner -> db -> engine.
add_library(fracmap_runner cells.cpp run_cost.cpp run_record.cpp runner.cpp slurm.cpp)
add_library(fracmap::runner ALIAS fracmap_runner)
target_link_libraries(fracmap_runner PUBLIC fracmap::study fracmap::db fracmap::engine TBB::tbb fmt::fmt)
fracmap_set_warnings(fracmap_runner)
