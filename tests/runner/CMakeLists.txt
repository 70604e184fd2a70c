fracmap_test(test_runner test_runner.cpp LIBS fracmap::runner fracmap::study fracmap::db TIMEOUT 120)

# `fracmap run` through the real binary: kill -9, SIGINT, readers while it
# runs, the specimen cache, determinism across -j/-t.
add_test(NAME runner_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/runner_cli.sh $<TARGET_FILE:fracmap>)
set_tests_properties(runner_cli PROPERTIES TIMEOUT 180)
