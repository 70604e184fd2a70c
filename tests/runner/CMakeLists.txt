fracmap_test(test_runner test_runner.cpp LIBS fracmap::runner fracmap::study fracmap::db TIMEOUT 120)
fracmap_test(test_slurm test_slurm.cpp LIBS fracmap::runner fracmap::db TIMEOUT 60)

# `fracmap run` through the real binary: kill -9, SIGINT, readers while it
# runs, the specimen cache, determinism across -j/-t.
add_test(NAME runner_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner_cli.sh $<TARGET_FILE:fracmap>)
set_tests_properties(runner_cli PROPERTIES TIMEOUT 180)

# The shipped Zhou study at the draft fidelity: 12 outcomes, idempotent, kill -9.
add_test(NAME zhou_study_draft
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/zhou_study.sh $<TARGET_FILE:fracmap>
          ${PROJECT_SOURCE_DIR}/studies/zhou2008.toml)
set_tests_properties(zhou_study_draft PROPERTIES TIMEOUT 1200)

# `fracmap merge` (issue 22): shards of `run --points` merge into what a local
# run makes; idempotent; other model versions and conflicting results refused.
add_test(NAME merge_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/merge_cli.sh $<TARGET_FILE:fracmap>
          ${PROJECT_SOURCE_DIR}/tests/scenes/tiny_lab.toml)
set_tests_properties(merge_cli PROPERTIES TIMEOUT 300)

# `fracmap slurm` on a single-node SLURM cluster the script starts and stops
# (issue 22; needs root and the slurm-wlm and munge packages, which
# scripts/install_deps.sh installs): submit, scancel mid-run, status,
# resubmit, merge, equal to a local run.
add_test(NAME slurm_cluster
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster.sh $<TARGET_FILE:fracmap>
          ${PROJECT_SOURCE_DIR}/tests/scenes/tiny_lab.toml)
set_tests_properties(slurm_cluster PROPERTIES TIMEOUT 600)

# `fracmap status` (issue 20): elapsed, ETA and the running points from a hand-built database.
fracmap_test(test_status_cli test_status_cli.cpp LIBS fracmap::runner fracmap::study fracmap::db TIMEOUT 60)
target_compile_definitions(test_status_cli PRIVATE FRACMAP_EXE="$<TARGET_FILE:fracmap>")
add_dependencies(test_status_cli fracmap)
