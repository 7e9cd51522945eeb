# rb_common: the few helpers every library shares (errors, strict YAML, JSON and CSV reading, names,
# atomic writes, thread CPU time, portable random numbers).
add_library(rb_common
  yaml_map.cpp
  atomic_file.cpp
  cpu_time.cpp
  names.cpp
  json_file.cpp
  dir_lock.cpp
  csv.cpp
  random.cpp
)
target_include_directories(rb_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rb_common PUBLIC yaml-cpp Eigen3::Eigen nlohmann_json::nlohmann_json)
