rb_add_test(backends_tests
  SOURCES scene_test.cpp flap_test.cpp parameters_test.cpp sheet_elasticity_test.cpp xpbd_test.cpp xpbd_kernels_test.cpp xpbd_sheet_test.cpp conformance_test.cpp
          bullet_soft_body_test.cpp simbody_sheet_forces_test.cpp simbody_backend_test.cpp
  LIBS rb_backends)
# xpbd_sheet_test and simbody_sheet_forces_test reach into headers private to backends/
# (xpbd/xpbd_sheet.h, simbody/sheet_forces.h).
target_include_directories(backends_tests PRIVATE ${PROJECT_SOURCE_DIR}/backends)
