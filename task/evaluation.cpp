#include "retractbench/task/evaluation.h"

#include <cmath>
#include <sstream>
#include <tuple>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {

GridEvaluation EvaluateGrid(RetractionTask& task, TaskPolicy& policy, std::uint64_t seed) {
  GridEvaluation e;
  e.backend = task.tissue().name();
  e.policy = policy.name();
  e.seed = seed;
  const std::vector<Eigen::Vector3d> starts = task.scene().evaluation_grid.Points();
  double exposure_sum = 0;
  int successes = 0, tears = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    EpisodeResult r = RunEpisode(task, policy, starts[i], seed + i);
    successes += r.success;
    tears += r.tear;
    if (r.success && std::isfinite(r.exposure)) exposure_sum += r.exposure;
    e.per_start.push_back(std::move(r));
  }
  const double n = static_cast<double>(starts.size());
  e.success_rate = successes / n;
  e.ate = exposure_sum / n;
  e.tear_rate = tears / n;
  return e;
}

nlohmann::json ToJson(const GridEvaluation& e) {
  nlohmann::json per = nlohmann::json::array();
  for (const EpisodeResult& r : e.per_start) per.push_back(ToJson(r));
  return {{"backend", e.backend},      {"policy", e.policy},
          {"starts", e.per_start.size()}, {"success_rate", e.success_rate},
          {"ate", e.ate},              {"tear_rate", e.tear_rate},
          {"sampling_seed", e.seed},   {"per_start", per}};
}

nlohmann::json WriteEvaluationFile(const std::filesystem::path& run_dir, const GridEvaluation& e,
                                   const std::filesystem::path& recorded_run_dir) {
  nlohmann::json j = ToJson(e);
  j["run_dir"] = (recorded_run_dir.empty() ? run_dir : recorded_run_dir).string();
  j["written_by"] = "eval";
  WriteFileAtomic(run_dir / ("evaluation-" + e.backend + ".json"), j.dump(2) + "\n");
  return j;
}

std::pair<int, int> ParseGridSize(const std::string& text, const std::string& option) {
  int nx = 0, ny = 0;
  char x = 0;
  std::istringstream in(text);
  std::string rest;
  if (!(in >> nx >> x >> ny) || x != 'x' || (in >> rest) || nx < 1 || ny < 1 || nx > 100 ||
      ny > 100) {
    throw Error(option + ": expected NXxNY with 1..100 each, e.g. 7x7, got \"" + text + "\"");
  }
  return {nx, ny};
}

void SetEvaluationGrid(Scene& scene, const std::string& text, const std::string& option) {
  std::tie(scene.evaluation_grid.nx, scene.evaluation_grid.ny) = ParseGridSize(text, option);
}

}  // namespace rb
