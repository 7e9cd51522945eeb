rb_add_test(rb_algorithms_test
  SOURCES networks_test.cpp losses_test.cpp classic_control_test.cpp ppo_test.cpp train_test.cpp
          hostile_checkpoint_test.cpp options_test.cpp
  LIBS rb_algorithms rb_test_expect)
