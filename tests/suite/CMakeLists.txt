rb_add_test(suite_tests
  SOURCES retraction_task_test.cpp episode_test.cpp compare_backends_test.cpp
          policy_field_test.cpp manifest_test.cpp train_benchmark_test.cpp options_test.cpp
  LIBS rb_suite)
