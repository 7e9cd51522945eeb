#include <filesystem>
#include <iostream>
#include <sstream>

#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/names.h"
#include "retractbench/suite/evaluation.h"
#include "retractbench/suite/exposure.h"

namespace rb {

// `eval --run DIR`: a trained retraction policy over the start grid, on its training backend
// (from the run's manifest) or another one (--backend: the transfer matrix).
void AddEvalCommand(CLI::App& app) {
  struct Options {
    std::string run, backend, grid;
    bool json = false, greedy = false;
    std::uint64_t seed = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate a trained policy over the start grid");
  cmd->add_option("--run", opt->run, "Run folder of a retraction training")->required();
  cmd->add_option("--backend", opt->backend, "Backend to evaluate on (default: the training one)");
  cmd->add_option("--grid", opt->grid, "NXxNY start grid (default: the scene's, 7x7)");
  cmd->add_option("--seed", opt->seed, "Seed of the action sampling")->capture_default_str();
  cmd->add_flag("--greedy", opt->greedy, "Most probable action instead of sampling");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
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
    if (!opt->grid.empty()) {
      int nx = 0, ny = 0;
      char x = 0;
      std::istringstream in(opt->grid);
      if (!(in >> nx >> x >> ny) || x != 'x' || nx < 1 || ny < 1 || nx > 100 || ny > 100) {
        throw Error("--grid: expected NXxNY with 1..100 each, e.g. 7x7, got \"" + opt->grid + "\"");
      }
      scene.evaluation_grid.nx = nx;
      scene.evaluation_grid.ny = ny;
    }
    auto policy = MakePolicyFromOption(run.string(), opt->greedy);
    RetractionTask task(scene, MakeBackend(backend, scene));
    Renderer renderer(scene);
    task.set_exposure_function(RasterExposure(renderer));
    const GridEvaluation e = EvaluateGrid(task, *policy, opt->seed);
    nlohmann::json j = ToJson(e);
    j["run_dir"] = run.string();
    const std::filesystem::path out = run / ("evaluation-" + backend + ".json");
    WriteFileAtomic(out, j.dump(2) + "\n");
    if (opt->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::printf("%s on %s: success %.2f, ATE %.3f, tears %.2f (%s)\n", run.string().c_str(),
                  backend.c_str(), e.success_rate, e.ate, e.tear_rate, out.string().c_str());
    }
  });
}

}  // namespace rb
