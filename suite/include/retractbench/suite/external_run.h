#pragma once
// Run folders for policies trained outside the suite (eval --policy-cmd, the Python module's
// evaluate()): the grid evaluation of a TaskPolicy, written as a folder `report` reads beside the
// suite's PPO and GAIL runs (docs/python.md, "External runs in a report").
#include <nlohmann/json.hpp>
#include <cstdint>
#include <filesystem>
#include <string>

#include "retractbench/task/evaluation.h"

namespace rb {

struct ExternalRunOptions {
  std::filesystem::path out;      // the run folder, e.g. runs/xpbd-mine-seed0; required
  std::string name = "external";  // the manifest's algo: common/names.h's rule, not ppo or gail
  std::string backend = "xpbd";  // evaluation backend (and the run's, for a new folder)
  std::string grid;                // NXxNY; empty: the scene's (7x7, the paper's 49 starts)
  int episode_steps = 0;           // episode limit in steps; 0: the scene's (2500)
  std::uint64_t seed = 0;          // episode i gets seed + i; recorded as the manifest's seed
  long long train_steps = 0;       // environment steps the policy trained for, as its author says
  std::string scene;               // scene file; empty: data/scenes/phantom-v1.yaml
  nlohmann::json details = nlohmann::json::object();  // the manifest's "external" object
  // Checks every field; on failure sets *why to a message naming the option.
  bool IsValid(std::string* why) const;
};

// The scene `options` evaluate on: the scene file with the grid and episode limit applied.
Scene ExternalEvaluationScene(const ExternalRunOptions& options);

// Runs `policy` from every start of the grid on options.backend, with tumour exposure measured by
// the offscreen renderer at success (EvaluateGrid). Writes nothing.
GridEvaluation EvaluateExternalPolicy(TaskPolicy& policy, const ExternalRunOptions& options);

// Writes the run folder: manifest.json (task retraction, algo = name, "external" details,
// finished), config.yaml (extrinsic strength 1), episodes.csv and updates.csv with their headers
// only (no training the suite saw) and evaluation-<backend>.json by WriteEvaluationFile. A new
// folder is assembled under a temporary name and renamed into place; an existing external run of
// the same name gains (or replaces) the evaluation on this backend. A folder holding anything
// else is refused. Returns the evaluation JSON.
nlohmann::json WriteExternalRun(const ExternalRunOptions& options, const GridEvaluation& e);

}  // namespace rb
