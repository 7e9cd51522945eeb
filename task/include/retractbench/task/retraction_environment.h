#pragma once
// The retraction task as the algorithms see it (rb::Environment): 12 observations, 3 branches of
// 3 actions. Branch index i maps to beta as ML-Agents' discrete actions did in the paper's
// environment: 0 -> 0 (no motion), 1 -> -1 (backward), 2 -> +1 (forward). Training episodes
// start uniformly in the scene's training box, drawn from the trainer's RNG.
#include <memory>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/environment.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

// {0, 1, 2} -> {0, -1, +1}, and back.
int BetaOfBranchIndex(int index);
int BranchIndexOfBeta(int beta);

class RetractionEnvironment final : public Environment {
 public:
  explicit RetractionEnvironment(std::unique_ptr<RetractionTask> task);
  std::string name() const override { return "retraction"; }
  int observation_size() const override { return 12; }
  std::vector<int> branch_sizes() const override { return {3, 3, 3}; }
  std::vector<double> Reset(Rng& rng) override;
  StepResult Step(const std::vector<int>& actions) override;

  RetractionTask& task() { return *task_; }

 private:
  std::unique_ptr<RetractionTask> task_;
};

// The task on backend `backend` (settled) with its shipped parameters, or with `parameters`, as
// the algorithms see it: the one way training, benchmarks and the Python module build it.
std::unique_ptr<RetractionEnvironment> MakeRetractionEnvironment(const Scene& scene,
                                                                 const std::string& backend);
std::unique_ptr<RetractionEnvironment> MakeRetractionEnvironment(const Scene& scene,
                                                                 const std::string& backend,
                                                                 const Parameters& parameters);

// A trained network acting on the task (for evaluation and `episode --policy RUN_DIR`).
// Stochastic sampling as ML-Agents does at inference by default; greedy as an option.
class NetworkPolicy final : public TaskPolicy {
 public:
  NetworkPolicy(Policy policy, bool greedy) : policy_(std::move(policy)), greedy_(greedy) {}
  std::string name() const override { return "network"; }
  void Reset(const RetractionTask&, std::uint64_t seed) override { rng_ = Rng(seed); }
  TaskAction Act(const RetractionTask& task) override;

 private:
  Policy policy_;
  bool greedy_;
  Rng rng_{0};
};

// Records `episodes` episodes of a task policy from training starts drawn from `rng`, in the
// algorithms' in-memory form (branch indices, decision-time observations).
Demonstrations RecordTaskDemonstrations(RetractionEnvironment& env, TaskPolicy& policy,
                                        int episodes, Rng& rng);

}  // namespace rb
