rb_add_test(backends_tests
  SOURCES scene_test.cpp flap_test.cpp parameters_test.cpp sheet_elasticity_test.cpp xpbd_test.cpp xpbd_kernels_test.cpp xpbd_sheet_test.cpp conformance_test.cpp
          bullet_soft_body_test.cpp bullet_world_test.cpp simbody_sheet_forces_test.cpp
          simbody_backend_test.cpp
  LIBS rb_backends rb_test_expect)
# xpbd_sheet_test, bullet_world_test and simbody_sheet_forces_test reach into headers private to
# backends/ (xpbd/xpbd_sheet.h, bullet_world.h, simbody/sheet_forces.h); bullet_world.h needs
# Bullet's headers and its float64 definitions.
target_include_directories(backends_tests PRIVATE ${PROJECT_SOURCE_DIR}/backends)
target_link_libraries(backends_tests PRIVATE PkgConfig::BULLET)
