#pragma once
// Environment throughput on one core: `retractbench bench env` and compare-backends use it.
// Measurements only; nothing here is asserted by tests.
#include <nlohmann/json.hpp>
#include <string>

#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"

namespace rb {

struct EnvBenchmarkOptions {
  int free_steps = 1'000'000;  // free-motion steps timed
  int grasped_steps = 3'000;   // grasped steps timed (retraction back and forth)

  bool IsValid(std::string* why) const;
};

struct EnvBenchmark {
  std::string backend;
  int nodes = 0;
  double free_steps_per_s = 0;
  double grasped_steps_per_s = 0;
  // The same per second of this thread's CPU time (what one uncontended core would do).
  double free_steps_per_cpu_s = 0;
  double grasped_steps_per_cpu_s = 0;
  double settle_s = 0;   // wall time to build and settle the flap
  double reset_ms = 0;   // wall time of one reset that restores the rest state
};

EnvBenchmark BenchmarkEnv(const Scene& scene, const std::string& backend, const Parameters& params,
                          const EnvBenchmarkOptions& options = {});
nlohmann::json ToJson(const EnvBenchmark& b);

}  // namespace rb
