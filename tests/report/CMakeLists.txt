fracmap_test(test_report test_report.cpp LIBS fracmap::report TIMEOUT 300)
fracmap_test(test_report_cli test_report_cli.cpp LIBS fracmap::db)
target_compile_definitions(test_report_cli PRIVATE FRACMAP_EXE="$<TARGET_FILE:fracmap>")
add_dependencies(test_report_cli fracmap)
