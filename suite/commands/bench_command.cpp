#include <iostream>

#include "commands/commands.h"
#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/algorithms/bench.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/error.h"
#include "retractbench/suite/benchmark.h"
#include "retractbench/suite/train_benchmark.h"

namespace rb {

void AddBenchCommand(CLI::App& app) {
  struct Options {
    std::string backend = "xpbd", scene, params;
    bool json = false;
    EnvBenchmarkOptions env;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* bench = app.add_subcommand("bench", "Measure throughput (see docs/PERFORMANCE.md)");
  bench->require_subcommand(1);
  CLI::App* env = bench->add_subcommand("env", "Environment steps per second on one core");
  env->add_option("--backend", opt->backend, "Tissue backend")->capture_default_str();
  env->add_option("--scene", opt->scene, "Scene YAML");
  env->add_option("--parameters", opt->params, "Backend parameter YAML");
  env->add_option("--free-steps", opt->env.free_steps, "Free-motion steps timed")
      ->capture_default_str()->check(CLI::Range(1, 100'000'000));
  env->add_option("--grasped-steps", opt->env.grasped_steps, "Grasped steps timed")
      ->capture_default_str()->check(CLI::Range(1, 10'000'000));
  env->add_flag("--json", opt->json, "Print one JSON object on stdout");
  struct TrainBenchOptions {
    std::string task = "retraction", algo = "ppo", backend = "xpbd", out;
    long long steps = 100'000;
    std::uint64_t seed = 0;
    bool json = false, from_scratch = false;
  };
  auto topt = std::make_shared<TrainBenchOptions>();
  CLI::App* train = bench->add_subcommand("train", "Training env steps per second, updates included");
  train->add_option("--task", topt->task, "retraction | cartpole | acrobot")->capture_default_str();
  train->add_option("--algo", topt->algo, "ppo | gail")->capture_default_str();
  train->add_option("--backend", topt->backend, "Tissue backend (retraction)")->capture_default_str();
  train->add_option("--steps", topt->steps, "Environment steps timed")
      ->capture_default_str()->check(CLI::Range(1000LL, 100'000'000LL));
  train->add_option("--seed", topt->seed, "Training seed (retraction)")->capture_default_str();
  train->add_flag("--from-scratch", topt->from_scratch,
                  "Retraction: no warm start (the young policy mostly moves freely)");
  train->add_option("--out", topt->out,
                    "Retraction: keep the run folder here (new or empty), e.g. for `eval`");
  train->add_flag("--json", topt->json, "Print one JSON object on stdout");
  train->callback([topt] {
    CheckAlgorithmName(topt->algo, "--algo");
    nlohmann::json j;
    if (topt->task == "retraction") {
      TrainBenchmarkOptions o;
      o.algo = topt->algo;
      o.steps = topt->steps;
      o.seed = topt->seed;
      o.warm_start = !topt->from_scratch;
      o.run_dir = topt->out;
      j = ToJson(BenchmarkTrain(LoadScene(DefaultScenePath()), topt->backend, o));
    } else {
      const TrainOptions options = LoadTrainOptions(PresetPath(DataDir(), topt->task, topt->algo));
      j = {{"task", topt->task},
           {"algo", topt->algo},
           {"steps", topt->steps},
           {"env_steps_per_s", BenchTrain(topt->task, topt->algo, options, topt->steps).env_steps_per_s}};
    }
    std::cout << (topt->json ? j.dump() : j.dump(2)) << "\n";
  });

  env->callback([opt] {
    const Scene scene = SceneFromOption(opt->scene);
    const Parameters params = ParametersFromOption(opt->backend, opt->params);
    const nlohmann::json j = ToJson(BenchmarkEnv(scene, opt->backend, params, opt->env));
    std::cout << (opt->json ? j.dump() : j.dump(2)) << "\n";
  });
}

}  // namespace rb
