#pragma once
// What the algorithms see of a task: vector observations, multi-discrete actions (one index per
// branch), a scalar reward, and the difference between a true terminal state and a truncation
// (time limit), which matters for bootstrapping. The library knows nothing else of the task.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "retractbench/common/random.h"

namespace rb {

struct StepResult {
  std::vector<double> observation;  // after the action
  double reward = 0.0;              // received for the action
  bool terminal = false;            // the MDP ended: no bootstrap for signals that use terminals
  bool truncated = false;           // the episode was cut (time limit): bootstrap as usual
};

class Environment {
 public:
  virtual ~Environment() = default;
  virtual std::string name() const = 0;
  virtual int observation_size() const = 0;
  virtual std::vector<int> branch_sizes() const = 0;  // one categorical action per branch
  // Starts an episode. Randomness comes from `rng` (the trainer's), so a run is reproducible.
  virtual std::vector<double> Reset(Rng& rng) = 0;
  // actions.size() == branch_sizes().size(), actions[i] in [0, branch_sizes()[i]).
  virtual StepResult Step(const std::vector<int>& actions) = 0;
  // Allowed actions for the next step, concatenated over branches (1 = allowed). Empty means
  // everything is allowed (ML-Agents' default when an agent writes no mask).
  virtual std::vector<std::uint8_t> ActionMask() const { return {}; }
};

// A validation task by name: "cartpole" (CartPole-v1) or "acrobot" (Acrobot-v1).
std::unique_ptr<Environment> MakeValidationEnvironment(const std::string& task);

}  // namespace rb
