#pragma once
// A trained policy for evaluation: the actor network, its action distribution and the
// observation normaliser, loaded from a training checkpoint.
#include <filesystem>
#include <optional>
#include <vector>

#include "retractbench/algorithms/losses.h"
#include "retractbench/algorithms/networks.h"

namespace rb {

class CheckpointReader;
class CheckpointWriter;

class Policy {
 public:
  Policy(Mlp actor, std::vector<int> branch_sizes, std::optional<Normalizer> normalizer);

  // `path` is a checkpoint file or a run folder (its latest checkpoint).
  static Policy Load(const std::filesystem::path& path);
  // The policy section of a checkpoint (the first section; see PpoTrainer::Save).
  static Policy Read(CheckpointReader& reader);
  void Write(CheckpointWriter& writer) const;

  // Samples an action per branch (or the most probable one if `greedy`). `mask` as
  // Environment::ActionMask(); empty = all allowed. `log_prob` receives the joint log-prob.
  std::vector<int> Act(const std::vector<double>& observation, Rng& rng, bool greedy,
                       const std::vector<std::uint8_t>& mask = {},
                       double* log_prob = nullptr) const;

  // Each branch's action probabilities, concatenated in branch order (branch_sizes() values
  // per branch; each branch sums to one). Exactly the distribution Act() samples from.
  std::vector<double> Probabilities(const std::vector<double>& observation) const;

  int observation_size() const { return actor_.input_size(); }
  const std::vector<int>& branch_sizes() const { return dist_.branch_sizes(); }
  const Mlp& actor() const { return actor_; }
  // The running observation normaliser the actor (and the critic) read through, if the run used one.
  const std::optional<Normalizer>& normalizer() const { return normalizer_; }

 private:
  Eigen::MatrixXd Logits(const std::vector<double>& observation) const;

  Mlp actor_;
  MultiCategorical dist_;
  std::optional<Normalizer> normalizer_;
};

// The newest checkpoint in run_dir/checkpoints, or empty if there is none.
std::filesystem::path LatestCheckpoint(const std::filesystem::path& run_dir);

}  // namespace rb
