fracmap_test(test_study_units test_units.cpp LIBS fracmap::study)
fracmap_test(test_study_canonical test_canonical.cpp LIBS fracmap::study)
fracmap_test(test_study_expand test_expand.cpp LIBS fracmap::study)
target_compile_definitions(test_study_expand PRIVATE
  FRACMAP_STUDIES_DIR="${PROJECT_SOURCE_DIR}/studies")

# The broken corpus through the real binary: exit 2 at the expected line:col.
add_test(NAME study_broken_corpus
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/broken_corpus.sh $<TARGET_FILE:fracmap>
          ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME study_good_files
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/good_files.sh $<TARGET_FILE:fracmap>
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/studies)

# The extremes study (issue 8) at its small base size.
add_test(NAME study_extremes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/extremes.sh $<TARGET_FILE:fracmap>
          ${PROJECT_SOURCE_DIR}/studies/extremes.toml)
set_tests_properties(study_extremes PROPERTIES TIMEOUT 900)
fracmap_test(test_field_reference test_field_reference.cpp LIBS fracmap::study)
target_compile_definitions(test_field_reference PRIVATE
  FRACMAP_RECORDS_DIR="${PROJECT_SOURCE_DIR}/studies/records")
