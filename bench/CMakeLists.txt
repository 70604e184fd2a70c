# Benchmarks print figures and never fail on time; not part of ctest.
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE fracmap::engine)
fracmap_set_warnings(engine_bench)
add_executable(runner_bench runner_bench.cpp)
target_link_libraries(runner_bench PRIVATE fracmap::runner fracmap::study fmt::fmt)
target_include_directories(runner_bench PRIVATE ${PROJECT_SOURCE_DIR})
fracmap_set_warnings(runner_bench)
