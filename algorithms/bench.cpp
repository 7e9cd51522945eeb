#include "retractbench/algorithms/bench.h"

#include <chrono>
#include <random>

#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/error.h"

namespace rb {

Demonstrations ScriptedCartPoleDemos(int episodes, Rng& rng) {
  CartPole env;
  Demonstrations d;
  d.observation_size = 4;
  d.branch_sizes = {2};
  for (int i = 0; i < episodes; ++i) {
    DemoEpisode e;
    std::vector<double> obs = env.Reset(rng);
    while (true) {
      // Push the cart under the pole: a PD law on the angle with a little cart feedback.
      const double u = obs[2] + 0.5 * obs[3] + 0.01 * obs[0] + 0.1 * obs[1];
      const std::vector<int> a = {u > 0 ? 1 : 0};
      StepResult r = env.Step(a);
      e.Append(obs, a, r);
      if (r.terminal || r.truncated) break;
      obs = std::move(r.observation);
    }
    d.episodes.push_back(std::move(e));
  }
  return d;
}

BenchTrainResult BenchTrain(const std::string& task, const std::string& algo,
                            TrainOptions options, std::int64_t steps,
                            const Demonstrations* demos) {
  if (!IsAlgorithmName(algo)) throw Error("unknown algorithm '" + algo + "'");
  auto env = MakeValidationEnvironment(task);
  Demonstrations scripted;
  if (algo == "gail" && demos == nullptr) {
    if (task != "cartpole") throw Error("bench: GAIL on " + task + " needs demonstrations");
    Rng rng(12345);
    scripted = ScriptedCartPoleDemos(10, rng);
    demos = &scripted;
  }
  options.max_steps = steps;
  options.checkpoint_interval = steps + 1;  // no intermediate checkpoints
  std::random_device rd;  // only names the scratch folder
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rb-bench-" + task + "-" + algo + "-" + std::to_string(rd()));
  const auto t0 = std::chrono::steady_clock::now();
  TrainResult r = Train(options, *env, demos, dir);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::remove_all(dir);
  return {task, algo, r.steps, s, static_cast<double>(r.steps) / s};
}

}  // namespace rb
