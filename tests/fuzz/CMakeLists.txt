# libFuzzer targets, one per reader (cmake/fuzz.cmake; run by run_fuzz.sh).
foreach(name IN ITEMS fuzz_study fuzz_scene)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fracmap::study)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  fracmap_set_warnings(${name})
endforeach()
