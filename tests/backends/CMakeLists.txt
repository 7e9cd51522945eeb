rb_add_test(backends_tests
  SOURCES scene_test.cpp flap_test.cpp parameters_test.cpp sheet_elasticity_test.cpp bullet_test.cpp conformance_test.cpp
  LIBS rb_backends)
