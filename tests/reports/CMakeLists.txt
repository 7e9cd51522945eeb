rb_add_test(reports_tests
  SOURCES bootstrap_test.cpp learning_curves_test.cpp heatmaps_test.cpp tables_test.cpp
          runs_test.cpp report_test.cpp variants_report_test.cpp hostile_test.cpp options_test.cpp value_line_test.cpp
  LIBS rb_reports rb_test_support rb_test_expect
  LABELS sanitize)
