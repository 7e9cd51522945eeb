rb_add_test(suite_tests
  SOURCES compare_backends_test.cpp manifest_test.cpp train_benchmark_test.cpp train_run_test.cpp
          names_test.cpp options_test.cpp
  LIBS rb_suite rb_test_expect)
