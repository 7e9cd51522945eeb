rb_add_test(task_tests
  SOURCES retraction_task_test.cpp episode_test.cpp policy_field_test.cpp network_io_test.cpp value_line_pulling_test.cpp
  LIBS rb_task)
