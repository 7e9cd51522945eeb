rb_add_test(backends_tests
  SOURCES scene_test.cpp flap_test.cpp sheet_elasticity_test.cpp bullet_test.cpp conformance_test.cpp
          simbody_sheet_forces_test.cpp
  LIBS rb_backends)
# simbody_sheet_forces_test.cpp tests a header private to backends/ (simbody/sheet_forces.h).
target_include_directories(backends_tests PRIVATE ${PROJECT_SOURCE_DIR}/backends)
