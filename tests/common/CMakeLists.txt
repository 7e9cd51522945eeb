rb_add_test(common_tests SOURCES yaml_map_test.cpp atomic_file_test.cpp names_test.cpp LIBS rb_common)
