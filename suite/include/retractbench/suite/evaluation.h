#pragma once
// Evaluation of a policy over the scene's start grid (the paper's 49 starts, Sec. IV-A): one
// episode per start, recording success, tumour exposure, grasp point, steps and tear. ATE is the
// mean exposure over the starts, unsuccessful episodes counting 0 (docs/exposure.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/suite/episode.h"

namespace rb {

struct GridEvaluation {
  std::string backend, policy;
  std::vector<EpisodeResult> per_start;  // in StartGrid::Points() order
  double success_rate = 0;
  double ate = 0;
  double tear_rate = 0;
};

// Runs `policy` from every grid start; episode i uses seed `seed + i`.
GridEvaluation EvaluateGrid(RetractionTask& task, TaskPolicy& policy, std::uint64_t seed);

nlohmann::json ToJson(const GridEvaluation& e);

}  // namespace rb
