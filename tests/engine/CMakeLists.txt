fracmap_test(test_contact_law test_contact_law.cpp LIBS fracmap::engine)
