# libFuzzer build of the study and scene readers (tests/fuzz/): clang only,
# configured on its own (tests/fuzz/run_fuzz.sh does it), never mixed with
# the normal gcc build. Every library is instrumented for coverage and built
# with ASan + UBSan; toml++ is compiled header-only here so its parser is
# instrumented and sanitized too, not just linked from the Debian .so.
if(NOT FRACMAP_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FRACMAP_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
if(FRACMAP_ASAN OR FRACMAP_TSAN)
  message(FATAL_ERROR "FRACMAP_FUZZ brings its own sanitizers: leave FRACMAP_ASAN/TSAN off")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)
set_target_properties(tomlplusplus::tomlplusplus PROPERTIES
  INTERFACE_COMPILE_OPTIONS "-DTOML_HEADER_ONLY=1")
