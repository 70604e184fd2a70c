fracmap_test(test_db_schema test_schema.cpp LIBS fracmap::db)
fracmap_test(test_db_writer test_writer.cpp LIBS fracmap::db)
fracmap_test(test_db_query test_query.cpp LIBS fracmap::db)
