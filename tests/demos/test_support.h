#pragma once
// One settled xpbd task shared by a test binary (settling takes a fraction of a second, but
// every test needing it would pay again).
#include <memory>

#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/task/retraction_task.h"

namespace rb::testing_support {

inline const Scene& TestScene() {
  static const Scene scene = LoadScene(DefaultScenePath());
  return scene;
}

inline RetractionTask& TestTask() {
  static RetractionTask task(TestScene(), MakeBackend("xpbd", TestScene()));
  return task;
}

}  // namespace rb::testing_support
