#pragma once
// Evaluation of a policy over the scene's start grid (the paper's 49 starts, Sec. IV-A): one
// episode per start, recording success, tumour exposure, grasp point, steps and tear. ATE is the
// mean exposure over the starts, unsuccessful episodes counting 0 (docs/exposure.md).
#include <nlohmann/json.hpp>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "retractbench/task/episode.h"

namespace rb {

struct GridEvaluation {
  std::string backend, policy;
  std::uint64_t seed = 0;                // sampling seed of the first start; start i used seed + i
  std::vector<EpisodeResult> per_start;  // in StartGrid::Points() order
  double success_rate = 0;
  double ate = 0;
  double tear_rate = 0;
};

// Runs `policy` from every grid start; episode i uses seed `seed + i`.
GridEvaluation EvaluateGrid(RetractionTask& task, TaskPolicy& policy, std::uint64_t seed);

nlohmann::json ToJson(const GridEvaluation& e);

// ToJson(e) has "sampling_seed": e.seed.
// Writes ToJson(e) plus "run_dir" and "written_by": "eval" to RUN_DIR/evaluation-<backend>.json
// (atomically): the file the report reads for every run, trained or external (the suite's jobs
// write theirs with "written_by": "suite"). `recorded_run_dir` (default: run_dir) is the
// "run_dir" recorded, for a folder assembled under a temporary name. Returns the JSON written.
nlohmann::json WriteEvaluationFile(const std::filesystem::path& run_dir, const GridEvaluation& e,
                                   const std::filesystem::path& recorded_run_dir = {});

// "NXxNY" (1..100 each, e.g. "7x7") -> {NX, NY}; throws rb::Error naming `option` otherwise.
std::pair<int, int> ParseGridSize(const std::string& text, const std::string& option);
// The same as the scene's evaluation grid size. The grid keeps the scene's extent.
void SetEvaluationGrid(Scene& scene, const std::string& text, const std::string& option);

}  // namespace rb
