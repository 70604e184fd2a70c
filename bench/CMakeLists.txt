# Benchmarks print figures and never fail on time; not part of ctest.
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE fracmap::engine)
fracmap_set_warnings(engine_bench)
