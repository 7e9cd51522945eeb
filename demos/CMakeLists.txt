# rb_demos: demonstrations for GAIL. The on-disk format, the human-like scripted expert that
# makes the default set, imports of dVRK recordings and ML-Agents .demo files, and inspection.
# OpenCV (core, imgproc, imgcodecs only) writes the top-view PNG; Debian ships no
# OpenCVConfig.cmake for just those -dev packages, so headers and libraries are found directly.
find_path(RB_DEMOS_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(RB_DEMOS_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  list(APPEND RB_DEMOS_OPENCV_LIBRARIES ${RB_DEMOS_OPENCV_${module}_LIBRARY})
endforeach()

add_library(rb_demos
  demo_file.cpp
  human_like_expert.cpp
  generate.cpp
  inspect.cpp
  psm_kinematics.cpp
  replay.cpp
  dvrk_import.cpp
  mlagents_import.cpp
)
target_include_directories(rb_demos PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# SYSTEM: OpenCV 4.6's headers trip C++20's -Wdeprecated-enum-enum-conversion; not our warnings.
target_include_directories(rb_demos SYSTEM PRIVATE ${RB_DEMOS_OPENCV_INCLUDE_DIR})
target_link_libraries(rb_demos PUBLIC rb_task rb_common nlohmann_json::nlohmann_json
                               PRIVATE ${RB_DEMOS_OPENCV_LIBRARIES})
