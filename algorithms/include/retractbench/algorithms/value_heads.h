#pragma once
// What a checkpoint's critic believes: each reward signal's value head (extrinsic, gail), read
// from a training checkpoint beside its policy, for diagnostics (`diagnose value-line`). The
// critic reads the observation as the actor does, through the run's normaliser if it has one.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "retractbench/algorithms/networks.h"
#include "retractbench/algorithms/policy.h"

namespace rb {

class ValueHeads {
 public:
  // `checkpoint` is a .ckpt file written by training (PpoTrainer::Save); throws rb::Error naming
  // it if it is not one, or its critic does not fit its policy.
  static ValueHeads Load(const std::filesystem::path& checkpoint);

  const Policy& policy() const { return policy_; }
  // The signals in the critic's output order: "extrinsic" and/or "gail".
  const std::vector<std::string>& signal_names() const { return names_; }
  std::int64_t step() const { return step_; }  // the trainer's step at the checkpoint
  // V of each signal at `observation` (the network's layout), in signal_names() order.
  std::vector<double> Values(const std::vector<double>& observation) const;

 private:
  ValueHeads(Policy policy, Mlp critic, std::vector<std::string> names, std::int64_t step)
      : policy_(std::move(policy)), critic_(std::move(critic)), names_(std::move(names)), step_(step) {}
  Policy policy_;
  Mlp critic_;
  std::vector<std::string> names_;
  std::int64_t step_ = 0;
};

// The checkpoints of a run folder (RUN/checkpoints/step-*.ckpt), oldest first, with their steps.
std::vector<std::pair<std::int64_t, std::filesystem::path>> RunCheckpoints(const std::filesystem::path& run_dir);

}  // namespace rb
