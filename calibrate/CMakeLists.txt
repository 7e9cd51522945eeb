# rb_calibrate: phantom measurements (format), the independent shell FEM phantom reference, the
# replay of a measurement protocol on a tissue backend, the Ceres fit of its parameters and the
# check of the reference's uniqueness against a backend.
find_package(Ceres REQUIRED)
add_library(rb_calibrate
  measurements.cpp
  shell_fem.cpp
  phantom.cpp
  replay.cpp
  calibrate.cpp
  calibration_json.cpp
  equilibria.cpp
)
target_include_directories(rb_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_calibrate PUBLIC rb_backends rb_common Ceres::ceres nlohmann_json::nlohmann_json)
