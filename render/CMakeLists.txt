# rb_render: offscreen rendering (OSMesa) and the tumour-exposure metric (OpenCV HSV mask).
#
# Link order matters: OSMesa exports the gl* entry points and must be the only GL library. Never
# link OpenGL::GL / libGL here (GLVND's libGL would win symbol resolution and draw nothing;
# docs/exposure.md, Pitfalls), and only OpenCV's core, imgproc and imgcodecs (highgui drags in
# libGL through Qt). Debian ships no OpenCVConfig.cmake with just those -dev packages, so the
# headers and libraries are found directly.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(RB_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(RB_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND RB_OPENCV_LIBRARIES ${RB_OPENCV_${module}_LIBRARY})
endforeach()

add_library(rb_render
  camera_model.cpp
  fat_mesh.cpp
  renderer.cpp
  exposure.cpp
  images.cpp
  render_options.cpp
)
target_include_directories(rb_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# SYSTEM: OpenCV 4.6's headers trip C++20's -Wdeprecated-enum-enum-conversion; not our warnings.
target_include_directories(rb_render SYSTEM PUBLIC ${RB_OPENCV_INCLUDE_DIR})
target_link_libraries(rb_render PUBLIC rb_backends rb_common Eigen3::Eigen ${RB_OPENCV_LIBRARIES}
                                PRIVATE PkgConfig::OSMESA)

# Speed of one exposure measurement (docs/PERFORMANCE.md, "Rendering and exposure").
add_executable(rb_render_bench tools/render_bench.cpp)
target_link_libraries(rb_render_bench PRIVATE rb_render)
