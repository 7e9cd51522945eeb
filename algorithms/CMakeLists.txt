# rb_algorithms: PPO and GAIL with ML-Agents semantics, Eigen networks, validation tasks.
# Knows nothing of tissue (docs/ARCHITECTURE.md).
add_library(rb_algorithms
  networks.cpp
  products.cpp
  adam.cpp
  losses.cpp
  gail.cpp
  ppo.cpp
  policy.cpp
  value_heads.cpp
  checkpoint.cpp
  options.cpp
  demonstrations.cpp
  train.cpp
  algorithm_names.cpp
  bench.cpp
  cartpole.cpp
  acrobot.cpp
)
target_include_directories(rb_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The products must be Eigen's bits: never a fused multiply-add (products.h).
set_source_files_properties(products.cpp networks.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_link_libraries(rb_algorithms PUBLIC rb_common Eigen3::Eigen)

add_executable(rb_train_validation tools/train_validation.cpp)
target_link_libraries(rb_train_validation PRIVATE rb_algorithms nlohmann_json::nlohmann_json)
