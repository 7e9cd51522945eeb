rb_add_test(common_tests SOURCES yaml_map_test.cpp atomic_file_test.cpp names_test.cpp dir_lock_test.cpp csv_test.cpp LIBS rb_common LABELS sanitize)
