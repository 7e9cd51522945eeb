# rb_runner: suite jobs and their executors (local process pool, Slurm). A layer above rb_suite
# and rb_demos: a job needs the suite file and the demonstration reader.
add_library(rb_runner
  job.cpp
  evaluation_seeds.cpp
  progress.cpp
  local_executor.cpp
  slurm_executor.cpp
)
target_include_directories(rb_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_runner PUBLIC rb_suite rb_demos)
