#include <filesystem>
#include <iostream>

#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/names.h"
#include "retractbench/runner/evaluation_seeds.h"
#include "retractbench/task/evaluation.h"
#include "retractbench/task/exposure.h"
#include "retractbench/task/external_policy.h"
#include "retractbench/suite/external_run.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/task/evaluation.h"
#include "retractbench/task/exposure.h"
#include "retractbench/task/external_policy.h"

namespace rb {

// `eval --run DIR`: a trained retraction policy over the start grid, on its training backend
// (from the run's manifest) or another one (--backend: the transfer matrix).
// `eval --policy-cmd CMD --out DIR`: a policy process speaking JSON lines (docs/python.md), written
// as an external run folder the report reads beside trained runs.
void AddEvalCommand(CLI::App& app) {
  struct Options {
    std::string run, backend, grid, policy_cmd, out, name = "external";
    bool json = false, greedy = false, force = false;
    std::uint64_t seed = 0;
    double policy_timeout = 30;
    int episode_steps = 0;
    long long train_steps = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a trained or external policy over the start grid");
  auto* run_opt = cmd->add_option("--run", opt->run, "Run folder of a retraction training");
  auto* cmd_opt = cmd->add_option("--policy-cmd", opt->policy_cmd,
                                  "Shell command of an external policy (JSON lines on stdin/stdout, docs/python.md)");
  run_opt->excludes(cmd_opt);
  cmd->add_option("--backend", opt->backend, "Backend to evaluate on (default: the training one; xpbd for --policy-cmd)");
  cmd->add_option("--grid", opt->grid, "NXxNY start grid (default: the scene's, 7x7)");
  cmd->add_option("--seed", opt->seed, "Seed of the action sampling (episode i: seed + i)")->capture_default_str();
  cmd->add_flag("--greedy", opt->greedy, "Most probable action instead of sampling (--run)");
  cmd->add_flag("--force", opt->force, "--run: replace an evaluation file the suite wrote");
  cmd->add_option("--out", opt->out, "--policy-cmd: the run folder to write, e.g. runs/xpbd-mine-seed0");
  cmd->add_option("--name", opt->name, "--policy-cmd: the policy's name in the report (lower-case letters, digits, _ and -)")
      ->capture_default_str();
  cmd->add_option("--policy-timeout", opt->policy_timeout, "--policy-cmd: seconds allowed per reply")
      ->capture_default_str();
  cmd->add_option("--episode-steps", opt->episode_steps, "--policy-cmd: episode limit (0: the scene's)")
      ->capture_default_str();
  cmd->add_option("--train-steps", opt->train_steps,
                  "--policy-cmd: environment steps the policy trained for (recorded in the manifest)")
      ->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    if (opt->run.empty() && opt->policy_cmd.empty()) throw Error("eval: expected --run DIR or --policy-cmd CMD");
    if (!opt->policy_cmd.empty()) {
      if (opt->out.empty()) throw Error("--policy-cmd: expected --out DIR (the run folder to write)");
      ExternalRunOptions run;
      run.out = opt->out;
      run.name = opt->name;
      run.backend = opt->backend.empty() ? "xpbd" : opt->backend;
      run.grid = opt->grid;
      run.episode_steps = opt->episode_steps;
      run.seed = opt->seed;
      run.train_steps = opt->train_steps;
      run.details = {{"command", opt->policy_cmd}, {"protocol", 1}};
      std::string why;
      if (!run.IsValid(&why)) throw Error("--" + why);
      // A bad grid or scene fails before the policy process starts.
      if (!opt->grid.empty()) {
        Scene probe;
        SetEvaluationGrid(probe, opt->grid, "--grid");
      }
      ExternalEvaluationScene(run);
      ProcessPolicy policy({opt->policy_cmd, opt->policy_timeout, run.backend});
      const GridEvaluation e = EvaluateExternalPolicy(policy, run);
      policy.Finish();
      const nlohmann::json j = WriteExternalRun(run, e);
      if (opt->json) {
        std::cout << j.dump() << "\n";
      } else {
        std::printf("%s (%s) on %s: success %.2f, ATE %.3f, tears %.2f (%s)\n", opt->out.c_str(),
                    run.name.c_str(), run.backend.c_str(), e.success_rate, e.ate, e.tear_rate,
                    (std::filesystem::path(opt->out) / ("evaluation-" + run.backend + ".json")).c_str());
      }
      return;
    }
    const std::filesystem::path run = opt->run;
    const std::filesystem::path manifest_path = run / "manifest.json";
    const nlohmann::json manifest = LoadJsonFile(manifest_path);
    if (!manifest.is_object() || !manifest.contains("task") || manifest["task"] != "retraction") {
      throw Error(manifest_path.string() + ": key 'task': expected \"retraction\"");
    }
    if (opt->backend.empty() && !(manifest.contains("backend") && manifest["backend"].is_string())) {
      throw Error(manifest_path.string() + ": key 'backend': expected a string (or pass --backend)");
    }
    // The backend names the output file evaluation-BACKEND.json: the names rule first.
    const std::string backend = CheckName(
        opt->backend.empty() ? manifest["backend"].get<std::string>() : opt->backend,
        opt->backend.empty() ? manifest_path.string() + ": key 'backend'" : std::string("--backend"));
    Scene scene = LoadScene(DefaultScenePath());
    ApplyManifestTaskOptions(manifest, manifest_path.string(), &scene);
    if (!opt->grid.empty()) SetEvaluationGrid(scene, opt->grid, "--grid");
    // A suite's evaluation used the suite's seeds (EvaluationSeed) and settings; replacing it
    // with this one would change the suite's report without a trace.
    const std::filesystem::path out = run / ("evaluation-" + backend + ".json");
    if (!opt->force && WrittenBySuite(out)) {
      throw Error(out.string() + ": written by the suite (its sampling seeds, repetitions and "
                  "settings); not replaced: pass --force to overwrite it, or evaluate a copy of the run folder");
    }
    auto policy = MakePolicyFromOption(run.string(), opt->greedy);
    RetractionTask task(scene, MakeBackend(backend, scene));
    Renderer renderer(scene);
    task.set_exposure_function(RasterExposure(renderer));
    const GridEvaluation e = EvaluateGrid(task, *policy, opt->seed);
    const nlohmann::json j = WriteEvaluationFile(run, e);
    if (opt->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::printf("%s on %s: success %.2f, ATE %.3f, tears %.2f (%s)\n", run.string().c_str(),
                  backend.c_str(), e.success_rate, e.ate, e.tear_rate, out.string().c_str());
    }
  });
}

}  // namespace rb
