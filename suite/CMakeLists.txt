# rb_suite: what the suite and the CLI add on the task (rb_task): run manifests, suite files,
# external run folders, benchmarks and compare-backends; the `retractbench` executable is a thin
# CLI over it and the runner.
add_library(rb_suite
  benchmark.cpp
  train_benchmark.cpp
  manifest.cpp
  train_run.cpp
  suite_config.cpp
  compare_backends.cpp
  external_run.cpp
)
target_include_directories(rb_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_suite PUBLIC rb_task rb_backends rb_render rb_algorithms rb_calibrate rb_common
                               nlohmann_json::nlohmann_json)

add_executable(retractbench
  main.cpp
  commands/episode_command.cpp
  commands/bench_command.cpp
  commands/run_command.cpp
  commands/render_command.cpp
  commands/train_command.cpp
  commands/eval_command.cpp
  commands/demos_command.cpp
  commands/job_command.cpp
  commands/compare_command.cpp
  commands/report_command.cpp
  commands/calibrate_command.cpp
  commands/policy_field_command.cpp
  commands/diagnose_command.cpp
  commands/output_checks.cpp
)
target_include_directories(retractbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(retractbench PRIVATE rb_suite rb_demos rb_runner rb_reports rb_calibrate
                                           CLI11::CLI11)
target_compile_definitions(rb_suite PRIVATE RETRACTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The commit being built, for run manifests: regenerated at every build (cmake/build_info.cmake).
set(RB_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/retractbench_build_info.h)
add_custom_target(rb_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${RB_BUILD_INFO}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${RB_BUILD_INFO}
  COMMENT "Recording the git commit of the build")
add_dependencies(rb_suite rb_build_info)
target_include_directories(rb_suite PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_subdirectory(runner)
