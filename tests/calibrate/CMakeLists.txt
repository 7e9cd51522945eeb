rb_add_test(calibrate_tests
  SOURCES measurements_test.cpp replay_test.cpp shell_fem_test.cpp identifiability_test.cpp equilibria_test.cpp heldout_test.cpp
          options_test.cpp ceres_fit_test.cpp
  LIBS rb_calibrate rb_test_expect)
