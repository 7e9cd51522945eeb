rb_add_test(render_tests
  SOURCES renderer_test.cpp exposure_test.cpp images_test.cpp scene_exposure_test.cpp options_test.cpp
  LIBS rb_render rb_test_expect)
