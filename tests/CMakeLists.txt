include(GoogleTest)

# The shared fixtures (tests/db/db_fixtures.h, ...), included as "tests/...":
# the tests' own folder, not the repository root, so a test sees only the
# libraries it links (cmake/headers.cmake).
add_library(fracmap_test_fixtures INTERFACE)
fracmap_export_headers(fracmap_test_fixtures tests)

# One-line test registration: fracmap_test(name source... LIBS lib...)
function(fracmap_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} fracmap_test_fixtures GTest::gtest GTest::gtest_main)
  fracmap_set_warnings(${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

add_test(NAME engine_purity COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine_purity.sh ${PROJECT_SOURCE_DIR})
add_test(NAME cli_version COMMAND $<TARGET_FILE:fracmap> --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "fracmap [0-9]+\\.[0-9]+\\.[0-9]+.*SQLite")
add_test(NAME cli_help COMMAND $<TARGET_FILE:fracmap> --help)
add_test(NAME cli_bad_option COMMAND $<TARGET_FILE:fracmap> --no-such-option)
set_tests_properties(cli_bad_option PROPERTIES WILL_FAIL ON)
add_test(NAME cli_exit_codes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:fracmap>)
add_test(NAME labtest_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/labtest_cli.sh $<TARGET_FILE:fracmap>)
set_tests_properties(labtest_cli PROPERTIES TIMEOUT 300)
# Loaded permeability against the reference's 0.021 md (the open-fractures issue).
add_test(NAME loaded_permeability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/loaded_permeability.sh $<TARGET_FILE:fracmap>)
set_tests_properties(loaded_permeability PROPERTIES TIMEOUT 600)

# The study and scene readers under libFuzzer + ASan + UBSan (clang, a build
# folder of its own; tests/fuzz/run_fuzz.sh), 30 s per reader.
add_test(NAME fuzz_readers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz 30)
set_tests_properties(fuzz_readers PROPERTIES TIMEOUT 1500 LABELS fuzz)

add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(report)
add_subdirectory(studies)
add_subdirectory(runner)
add_subdirectory(layers)
add_test(NAME scene_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/scene_cli.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny_lab.toml analysis)
add_test(NAME until_decided COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/until_decided.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny_lab.toml)
set_tests_properties(until_decided PROPERTIES TIMEOUT 600)
set_tests_properties(scene_cli PROPERTIES TIMEOUT 300)
add_test(NAME scene_cli_rate100 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/scene_cli.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny_rate100.toml)
set_tests_properties(scene_cli_rate100 PROPERTIES TIMEOUT 300)
add_test(NAME field_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_cli.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_small.toml)
add_test(NAME field_scene_file COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_scene_file.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_small.toml)
add_test(NAME field_snapshot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_snapshot.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/field_small.toml)
add_test(NAME scene_cli_water COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/scene_cli.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny_water.toml)
set_tests_properties(scene_cli_water PROPERTIES TIMEOUT 600)
# Absurd runs end with a named status, also in the database (issue 19).
add_test(NAME absurd_runs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/absurd_runs.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set_tests_properties(absurd_runs PROPERTIES TIMEOUT 300)
# The estimate before a run and the --max-wall budget (issue 19, decision 0027).
add_test(NAME estimate_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/estimate_cli.sh $<TARGET_FILE:fracmap> ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set_tests_properties(estimate_cli PROPERTIES TIMEOUT 300)

# End-to-end runs of the laboratory scene (issue 5): theta 90 at (13, 3)
# MPa crosses, a very weak pre-fracture is not crossed, a very permeable
# one dilates (scenes/lab_dilate.toml says why its beta is 10, not 4).
foreach(case IN ITEMS "cross;cross" "weak;!cross" "dilate;dilate")
  list(GET case 0 name)
  list(GET case 1 expect)
  add_test(NAME lab_outcome_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scenes/lab_outcome.sh $<TARGET_FILE:fracmap>
            ${CMAKE_CURRENT_SOURCE_DIR}/scenes/lab_${name}.toml ${expect})
  set_tests_properties(lab_outcome_${name} PROPERTIES TIMEOUT 1800)
endforeach()

# KGD (issue 4): half-length against time in the fast laboratory block.
fracmap_test(test_kgd scenes/test_kgd.cpp LIBS fracmap::engine fracmap::study TIMEOUT 1200)
target_compile_definitions(test_kgd PRIVATE
  FRACMAP_KGD_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/scenes/kgd.toml")
# Injection never lost in a sealed block (the open-fractures issue).
fracmap_test(test_sealed_injection scenes/test_sealed_injection.cpp LIBS fracmap::engine fracmap::study TIMEOUT 900)
target_compile_definitions(test_sealed_injection PRIVATE
  FRACMAP_SEALED_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/scenes/sealed_block.toml")
# The smooth joint in a coupled run (decision 0043): determinism and effect.
fracmap_test(test_smooth_joint scenes/test_smooth_joint.cpp LIBS fracmap::engine fracmap::study)
target_compile_definitions(test_smooth_joint PRIVATE
  FRACMAP_TINY_LAB_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/scenes/tiny_lab.toml")
# Breakdown against Hubbert-Willis (issue 4): non-penetrating fluid, paper resolution.
fracmap_test(test_breakdown scenes/test_breakdown.cpp LIBS fracmap::engine fracmap::study TIMEOUT 1800)
target_compile_definitions(test_breakdown PRIVATE
  FRACMAP_BREAKDOWN_SCENE="${CMAKE_CURRENT_SOURCE_DIR}/scenes/breakdown.toml")
