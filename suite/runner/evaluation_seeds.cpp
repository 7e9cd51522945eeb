#include "retractbench/runner/evaluation_seeds.h"

#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"

namespace rb {

std::uint64_t EvaluationSeed(std::uint64_t train_seed, EvaluationGrid grid, int repetition) {
  if (repetition < 0 || repetition >= 100 || (grid == EvaluationGrid::kFrames && repetition != 0)) {
    throw Error("evaluation repetition " + std::to_string(repetition) +
                ": expected 0..99 (0 for the frames episode)");
  }
  const std::uint64_t block = 1'000'003ULL * (train_seed + 1);
  const std::uint64_t r = 1000ULL * static_cast<std::uint64_t>(repetition);
  switch (grid) {
    case EvaluationGrid::kTest: return block + r;
    case EvaluationGrid::kValidation: return block + 500'000ULL + r;
    case EvaluationGrid::kFrames: return block - 1;
  }
  return block;  // unreachable: every enumerator returns above
}

bool WrittenBySuite(const std::filesystem::path& evaluation_file) {
  if (!std::filesystem::exists(evaluation_file)) return false;
  const nlohmann::json e = LoadJsonFile(evaluation_file);
  if (e.is_object() && e.contains("written_by")) return e["written_by"] == "suite";
  const std::filesystem::path manifest_path = evaluation_file.parent_path() / "manifest.json";
  if (!std::filesystem::exists(manifest_path)) return false;
  const nlohmann::json m = LoadJsonFile(manifest_path);
  return m.is_object() && m.contains("command") && m["command"] == "suite";
}

}  // namespace rb
