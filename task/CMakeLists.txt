# rb_task: the retraction task (the paper's MDP) and what acts on it: the algorithms' environment
# adapter, scripted and external policies, episodes, grid evaluation, policy fields and frames.
add_library(rb_task
  retraction_task.cpp
  retraction_environment.cpp
  network_io.cpp
  policies.cpp
  episode.cpp
  evaluation.cpp
  policy_field.cpp
  value_line.cpp
  pulling.cpp
  frames.cpp
  external_policy.cpp
)
target_include_directories(rb_task PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Never link OpenGL::GL here: GL calls would go to GLVND and draw nothing (docs/exposure.md).
target_link_libraries(rb_task PUBLIC rb_backends rb_render rb_algorithms rb_common
                              nlohmann_json::nlohmann_json)
