#pragma once
// A synthetic RUNS_DIR with exactly the suite's layout: plausible learning curves (GAIL
// separating from PPO near 1M steps, PPO grasping by ~2.5M and retracting ~1M later) and grid
// evaluations near the paper's ATE. For tests and for looking at a report; never for results.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rb {

struct FakeRunsOptions {
  std::vector<std::string> backends = {"xpbd", "simbody"};
  std::vector<std::string> algos = {"ppo", "gail"};
  int seeds = 3;
  std::int64_t steps = 4'000'000;
  std::int64_t episode_length = 2500;
  double gail_extrinsic_strength = 0.2;  // as config.yaml of a GAIL run records it
  bool frames = true;                    // write frames/montage.png (a small gradient)
  bool policy_fields = true;             // write policy_field.csv (PPO retracts only low down)
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

// Writes RUNS_DIR/<backend>-<algo>-seed<N>/ for every combination.
void WriteFakeRuns(const std::filesystem::path& runs_dir, const FakeRunsOptions& options);

}  // namespace rb
