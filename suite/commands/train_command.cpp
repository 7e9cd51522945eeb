#include <filesystem>
#include <iostream>

#include "commands/commands.h"
#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/algorithms/bench.h"
#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/dir_lock.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/demos/demo_file.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/suite/train_run.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {
namespace {

struct TrainCommandOptions {
  std::string task = "retraction", algo = "ppo", backend = "xpbd", out, demos, hyper;
  std::uint64_t seed = 0;
  long long steps = 0;  // 0: the preset's max_steps
  bool json = false;
};

std::unique_ptr<Environment> MakeEnvironment(const std::string& task, const std::string& backend) {
  if (task == "retraction") return MakeRetractionEnvironment(LoadScene(DefaultScenePath()), backend);
  if (task == "cartpole" || task == "acrobot") return MakeValidationEnvironment(task);
  throw Error("--task: expected retraction, cartpole or acrobot, got '" + task + "'");
}

// Demonstrations for GAIL: for the retraction task a demonstration file (docs/formats.md,
// default data/demos/expert-35.csv); for the validation tasks the algorithms' plain CSV.
Demonstrations DemosFor(const TrainCommandOptions& o, Environment& env) {
  if (o.task == "retraction") {
    const std::filesystem::path path =
        o.demos.empty() ? DataDir() / "demos" / "expert-35.csv" : std::filesystem::path(o.demos);
    return LoadDemonstrations(path, LoadScene(DefaultScenePath()));
  }
  if (!o.demos.empty()) return LoadDemonstrationsCsv(o.demos, env.branch_sizes());
  throw Error("--algo gail: expected --demos FILE (demonstrations of " + o.task + ")");
}

}  // namespace

void AddTrainCommand(CLI::App& app) {
  auto opt = std::make_shared<TrainCommandOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train PPO or GAIL on a task (one run folder)");
  cmd->add_option("--task", opt->task, "retraction | cartpole | acrobot")->capture_default_str();
  cmd->add_option("--algo", opt->algo, "ppo | gail")->capture_default_str();
  cmd->add_option("--backend", opt->backend, "Tissue backend (retraction)")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed")->capture_default_str();
  cmd->add_option("--steps", opt->steps, "Environment steps (default: the preset's max_steps)")
      ->check(CLI::Range(1LL, 1'000'000'000LL));
  cmd->add_option("--out", opt->out, "Run folder (resumed if it holds a checkpoint)")->required()->check(WritableDirectory());
  cmd->add_option("--demos", opt->demos, "Demonstrations for GAIL");
  cmd->add_option("--hyperparameters", opt->hyper,
                  "Hyperparameter YAML (default data/hyperparameters/TASK-ALGO.yaml)");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    CheckAlgorithmName(opt->algo, "--algo");
    const std::filesystem::path preset =
        opt->hyper.empty() ? PresetPath(DataDir(), opt->task, opt->algo)
                           : std::filesystem::path(opt->hyper);
    TrainOptions options = LoadTrainOptions(preset);
    options.seed = opt->seed;
    if (opt->steps > 0) options.max_steps = opt->steps;
    auto env = MakeEnvironment(opt->task, opt->backend);
    std::optional<Demonstrations> demos;
    if (UsesDemonstrations(options)) demos = DemosFor(*opt, *env);

    const std::filesystem::path run_dir = opt->out;
    const DirLock lock(run_dir);  // one training per run folder
    TrainRunOptions run;
    run.run_dir = run_dir;
    run.manifest = [&] {
      nlohmann::json manifest = MakeManifest(
          {"train", opt->task, opt->algo, opt->task == "retraction" ? opt->backend : "",
           opt->seed, static_cast<long long>(options.max_steps)});
      manifest["hyperparameters_file"] = preset.string();
      if (opt->task == "retraction") manifest["max_episode_steps"] = LoadScene(DefaultScenePath()).task.max_steps;
      // Resuming from a checkpoint, the run started with the first session: its start_time stays
      // and this session is added to "resumes" (start time, checkpoint, build).
      const std::filesystem::path checkpoint = LatestCheckpoint(run_dir);
      if (!checkpoint.empty() && std::filesystem::exists(run_dir / "manifest.json")) {
        const nlohmann::json first = LoadJsonFile(run_dir / "manifest.json");
        if (first.is_object() && first.contains("start_time")) {
          nlohmann::json resumes = first.value("resumes", nlohmann::json::array());
          if (!resumes.is_array()) throw Error((run_dir / "manifest.json").string() + ": key 'resumes': expected an array");
          resumes.push_back({{"start_time", manifest["start_time"]},
                             {"checkpoint", checkpoint.filename().string()},
                             {"git_commit", manifest["git_commit"]},
                             {"git_dirty", manifest["git_dirty"]}});
          manifest["start_time"] = first["start_time"];
          manifest["resumes"] = std::move(resumes);
        }
      }
      return manifest;
    };
    const TrainResult r = TrainRun(options, *env, demos ? &*demos : nullptr, run).result;

    nlohmann::json j = {{"task", opt->task},
                        {"algo", opt->algo},
                        {"backend", opt->task == "retraction" ? opt->backend : ""},
                        {"seed", opt->seed},
                        {"steps", r.steps},
                        {"final_mean_return", r.final_mean_return},
                        {"episodes", r.episodes},
                        {"env_steps_per_s", r.env_steps_per_s},
                        {"resumed", r.resumed},
                        {"run_dir", run_dir.string()}};
    std::cout << (opt->json ? j.dump() : j.dump(2)) << "\n";
  });
}

}  // namespace rb
