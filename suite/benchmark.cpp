#include "retractbench/suite/benchmark.h"

#include <chrono>

#include "retractbench/common/cpu_time.h"
#include "retractbench/common/error.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_task.h"
#include "retractbench/common/validate.h"

namespace rb {

bool EnvBenchmarkOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "free_steps", free_steps, 1, 1'000'000'000) &&
         valid::InRange(why, "grasped_steps", grasped_steps, 1, 1'000'000'000);
}
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

EnvBenchmark BenchmarkEnv(const Scene& scene, const std::string& backend, const Parameters& params,
                          const EnvBenchmarkOptions& options) {
  CheckValid(options, "bench env");
  EnvBenchmark b;
  b.backend = backend;
  auto t0 = std::chrono::steady_clock::now();
  RetractionTask task(scene, MakeBackend(backend, scene, params));
  b.settle_s = Seconds(t0);
  b.nodes = task.tissue().lattice().size();

  // Free motion: sweeps along x high above the flap, so the tissue is never touched.
  const Eigen::Vector3d high(scene.workspace.min.x() + 0.01, 0, scene.workspace.max.z() - 0.01);
  task.Reset(high);
  int direction = 1;
  double checksum = 0;
  t0 = std::chrono::steady_clock::now();
  const double free_cpu0 = ThreadCpuSeconds();
  for (int i = 0; i < options.free_steps; ++i) {
    if (i % 200 == 0) direction = -direction;
    const TaskStep s = task.Step({direction, 0, 0});
    checksum += s.reward;
    if (s.truncated) task.Reset(high);
  }
  b.free_steps_per_s = options.free_steps / Seconds(t0);
  b.free_steps_per_cpu_s = options.free_steps / (ThreadCpuSeconds() - free_cpu0);

  // Grasped: grasp over the tumour, then move the fat back and forth between two points short of
  // the target (reaching it would end the episode).
  const Eigen::Vector3d start(scene.tumour.centre.x(), scene.tumour.centre.y(),
                              scene.evaluation_grid.z);
  ExpertPolicy expert;
  t0 = std::chrono::steady_clock::now();
  task.Reset(start);
  b.reset_ms = Seconds(t0) * 1e3;
  while (!task.grasped()) {
    if (task.Step(expert.Act(task)).truncated) throw Error("bench: the expert never grasped");
  }
  const Eigen::Vector3d goals[2] = {scene.target + Eigen::Vector3d(5e-3, 0, -5e-3),
                                    start - Eigen::Vector3d(0, 0, 5e-3)};
  int g = 0, timed = 0;
  double elapsed = 0, cpu = 0;
  while (timed < options.grasped_steps) {
    const TaskAction a = TowardAction(task.tip(), goals[g], scene.task.step);
    if (a == TaskAction{0, 0, 0}) {
      g = 1 - g;
      continue;
    }
    t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpuSeconds();
    const TaskStep s = task.Step(a);
    cpu += ThreadCpuSeconds() - c0;
    elapsed += Seconds(t0);
    ++timed;
    checksum += s.reward;
    if (!task.grasped() || s.truncated) {  // slipped or out of time: grasp again
      task.Reset(start);
      while (!task.grasped()) task.Step(expert.Act(task));
    }
  }
  b.grasped_steps_per_s = timed / elapsed;
  b.grasped_steps_per_cpu_s = timed / cpu;
  if (!std::isfinite(checksum)) throw Error("bench: non-finite rewards");
  return b;
}

nlohmann::json ToJson(const EnvBenchmark& b) {
  return {{"backend", b.backend},
          {"nodes", b.nodes},
          {"free_steps_per_s", b.free_steps_per_s},
          {"grasped_steps_per_s", b.grasped_steps_per_s},
          {"free_steps_per_cpu_s", b.free_steps_per_cpu_s},
          {"grasped_steps_per_cpu_s", b.grasped_steps_per_cpu_s},
          {"settle_s", b.settle_s},
          {"reset_ms", b.reset_ms}};
}

}  // namespace rb
