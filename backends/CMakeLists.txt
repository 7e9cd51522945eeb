# rb_backends: the scene, the shared flap lattice and measurements, the backend interface and
# registry, and one folder per physics engine.
# Simbody ships a CMake config with un-namespaced targets (SimTKsimbody, SimTKmath, SimTKcommon).
find_package(Simbody REQUIRED)
# rb_scene: the scene file reader alone (common and Eigen, no physics), so that rb_reports can
# read scenes with the one parser without linking Bullet or Simbody.
add_library(rb_scene scene.cpp)
target_include_directories(rb_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(rb_scene PRIVATE RETRACTBENCH_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(rb_scene PUBLIC rb_common Eigen3::Eigen)

add_library(rb_backends
  flap.cpp
  sheet_elasticity.cpp
  geometry.cpp
  parameters.cpp
  registry.cpp
  settle.cpp
  bullet_world.cpp
  xpbd/xpbd_tissue.cpp
  xpbd/xpbd_sheet.cpp
  xpbd/substep_loops.cpp
  bullet/soft_body_tissue.cpp
  simbody/sheet_forces.cpp
)
# The Simbody backend's force loops (simbody/sheet_forces.cpp) vectorise only where GCC may
# if-convert their min/max/select and call no libm for sqrt: neither flag changes a result (no
# errno, no floating-point traps are used). No contraction into FMA, so a build with FMA computes
# the same bits as one without.
set_source_files_properties(simbody/sheet_forces.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
# The xpbd backend's XPBD kernels: its AVX-512F path (target("avx512f"), which GCC lets use FMA)
# must not contract a * b + c, or it would differ from the SSE2 and scalar paths in the last bit.
# The substep loops' select vectorises only without trapping math (no traps are used).
set_source_files_properties(xpbd/xpbd_sheet.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
set_source_files_properties(xpbd/substep_loops.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")

# The Simbody backend is compiled as C++17: Simbody 3.7's index types (SimTK_DEFINE_UNIQUE_INDEX_TYPE)
# make every `index == index` ambiguous under C++20's reversed comparison candidates (upstream
# simbody#710, fixed by simbody#748 after 3.7; Debian 12 ships 3.7). Its sources include only
# C++17-clean project headers.
# It is also compiled without NDEBUG, whatever the build type: Debian builds Simbody with
# CMAKE_BUILD_TYPE=None (no -DNDEBUG), and SimTKcommon's CacheEntryInfo has debug-only members
# under `#ifndef NDEBUG`. With NDEBUG our inline copies of State internals get a different layout
# from the library's and realizeTopology() crashes (checked: nm shows the library exports the
# debug-only CacheEntryInfo::recordPrerequisiteVersions).
add_library(rb_backend_simbody OBJECT simbody/simbody_tissue.cpp simbody/simbody_elements.cpp)
set_target_properties(rb_backend_simbody PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_compile_options(rb_backend_simbody PRIVATE -UNDEBUG)
target_include_directories(rb_backend_simbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                      ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rb_backend_simbody PRIVATE rb_common Eigen3::Eigen SimTKsimbody)
target_sources(rb_backends PRIVATE $<TARGET_OBJECTS:rb_backend_simbody>)
target_include_directories(rb_backends PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rb_backends PUBLIC rb_scene rb_common Eigen3::Eigen PRIVATE PkgConfig::BULLET SimTKsimbody)

# Developer tool: times one backend (settle, grasped env steps/s) and prints JSON.
add_executable(rb_bench_backend tools/bench_backend.cpp)
target_link_libraries(rb_bench_backend PRIVATE rb_backends nlohmann_json::nlohmann_json)
target_include_directories(rb_bench_backend PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # xpbd/xpbd_tissue.h
