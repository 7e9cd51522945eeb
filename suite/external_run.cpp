#include "retractbench/suite/external_run.h"

#include <unistd.h>

#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/names.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/task/exposure.h"

namespace rb {
namespace fs = std::filesystem;

bool ExternalRunOptions::IsValid(std::string* why) const {
  // The name reaches folder names, file names and gnuplot scripts of the report: the one names
  // rule (common/names.h) that the report applies when it reads the manifest back.
  if (out.empty()) {
    *why = "out: expected a run folder path";
  } else if (!IsValidName(name)) {
    *why = "name: expected 1.." + std::to_string(kMaxNameLength) +
           " characters of [a-z0-9_-], starting with a letter or digit (it names report files), got \"" +
           ShownText(name) + "\"";
  } else if (IsAlgorithmName(name)) {
    *why = "name: \"" + name + "\" is the suite's own algorithm; an external policy needs another name";
  } else if (episode_steps < 0 || episode_steps > 1000000) {
    *why = "episode_steps: expected 0 (the scene's) or 1..1000000, got " + std::to_string(episode_steps);
  } else if (train_steps < 0) {
    *why = "train_steps: expected >= 0, got " + std::to_string(train_steps);
  } else if (!details.is_object()) {
    *why = "details: expected a JSON object";
  } else {
    return true;
  }
  return false;
}

Scene ExternalEvaluationScene(const ExternalRunOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  Scene scene = LoadScene(options.scene.empty() ? DefaultScenePath() : fs::path(options.scene));
  if (!options.grid.empty()) SetEvaluationGrid(scene, options.grid, "grid");
  if (options.episode_steps > 0) scene.task.max_steps = options.episode_steps;
  return scene;
}

GridEvaluation EvaluateExternalPolicy(TaskPolicy& policy, const ExternalRunOptions& options) {
  const Scene scene = ExternalEvaluationScene(options);
  RetractionTask task(scene, MakeBackend(options.backend, scene));
  Renderer renderer(scene);
  task.set_exposure_function(RasterExposure(renderer));
  return EvaluateGrid(task, policy, options.seed);
}

nlohmann::json WriteExternalRun(const ExternalRunOptions& options, const GridEvaluation& e) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  const fs::path out = options.out;
  const fs::path manifest_path = out / "manifest.json";
  if (fs::exists(manifest_path)) {
    nlohmann::json m;
    try {
      m = nlohmann::json::parse(ReadFile(manifest_path));
    } catch (const nlohmann::json::exception& ex) {
      throw Error(manifest_path.string() + ": malformed JSON: " + ex.what());
    }
    if (!m.is_object() || !m.contains("external") || m.value("algo", "") != options.name) {
      throw Error(out.string() + ": holds another run (manifest algo \"" +
                  (m.is_object() ? m.value("algo", "") : "") + "\"" +
                  (m.is_object() && m.contains("external") ? "" : ", not an external policy") +
                  "); choose another output folder");
    }
    const nlohmann::json j = WriteEvaluationFile(out, e);
    m["end_time"] = UtcNow();
    WriteFileAtomic(manifest_path, m.dump(2) + "\n");
    return j;
  }
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    throw Error(out.string() + ": exists and is not a run folder (no manifest.json); choose another output folder");
  }
  const Scene scene = ExternalEvaluationScene(options);
  nlohmann::json m = MakeManifest({"eval", "retraction", options.name, e.backend, options.seed,
                                   options.train_steps});
  m["external"] = options.details;
  m["max_episode_steps"] = scene.task.max_steps;
  m["evaluation_grid"] = {scene.evaluation_grid.nx, scene.evaluation_grid.ny};
  m["end_time"] = UtcNow();
  m["finished"] = true;

  // Assemble beside the target, then one rename: a reader sees no folder or a complete one.
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
  const fs::path tmp = out.parent_path() /
                       ("." + out.filename().string() + ".tmp-" + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    WriteFileAtomic(tmp / "config.yaml",
                    "# An external policy (retractbench eval --policy-cmd or retractbench.evaluate):\n"
                    "# the suite ran no trainer. The report reads the extrinsic strength only.\n"
                    "reward_signals:\n  extrinsic:\n    strength: 1.0\n");
    WriteFileAtomic(tmp / "episodes.csv", "step,episode,return,length,reward_extrinsic\n");
    WriteFileAtomic(tmp / "updates.csv", "step\n");
    const nlohmann::json j = WriteEvaluationFile(tmp, e, out);
    WriteFileAtomic(tmp / "manifest.json", m.dump(2) + "\n");
    if (fs::exists(out)) fs::remove(out);  // the empty folder checked above
    fs::rename(tmp, out);
    return j;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw;
  }
}

}  // namespace rb
