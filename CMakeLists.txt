cmake_minimum_required(VERSION 3.25)
project(retractbench VERSION 0.1.0 LANGUAGES CXX)

# Release by default: benchmarks and long trainings are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

option(RETRACTBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Bullet through pkg-config, not find_package(Bullet CONFIG): Debian's config file has relative
# include paths (bulletphysics/bullet3 issue #4624) and names BulletInverseDynamics, which
# libbullet-dev does not ship (it is in libbullet-extras-dev). We use the
# float64 build; every translation unit that includes Bullet gets BT_USE_DOUBLE_PRECISION from it.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# One library per top-level folder; dependencies point one way (docs/ARCHITECTURE.md):
# suite -> demos -> task -> {algorithms, backends, render}; calibrate -> backends; all -> common.
foreach(dir common backends render algorithms calibrate reports task demos suite python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(RETRACTBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
