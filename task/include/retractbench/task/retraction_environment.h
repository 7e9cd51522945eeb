#pragma once
// The retraction task as the algorithms see it (rb::Environment): 12 observations, 3 branches of
// 3 actions. Branch index i maps to beta as ML-Agents' discrete actions did in the paper's
// environment: 0 -> 0 (no motion), 1 -> -1 (backward), 2 -> +1 (forward). Training episodes
// start uniformly in the scene's training box, drawn from the trainer's RNG. A variant may change
// the network's layout (set_network_io: split observations, one 27-way branch; network_io.h).
#include <memory>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/environment.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/task/network_io.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

// {0, 1, 2} -> {0, -1, +1}, and back.
int BetaOfBranchIndex(int index);
int BranchIndexOfBeta(int beta);

// A training start on a demonstration's retraction path (grasped_start_share, docs/suite.md):
// the tip where the demonstration's gripper had just closed, and the demonstration's actions
// from there on, short of its last (the one that reached p_T).
struct GraspedStart {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  // m
  std::vector<TaskAction> path;
};

class RetractionEnvironment final : public Environment {
 public:
  explicit RetractionEnvironment(std::unique_ptr<RetractionTask> task);
  std::string name() const override { return "retraction"; }
  int observation_size() const override { return io_.observation_size(); }
  std::vector<int> branch_sizes() const override { return io_.branch_sizes(); }
  std::vector<double> Reset(Rng& rng) override;
  StepResult Step(const std::vector<int>& actions) override;

  RetractionTask& task() { return *task_; }
  // The network's observation and action layout (default: 12 values, three branches of 3).
  void set_network_io(const NetworkIo& io) { io_ = io; }
  const NetworkIo& network_io() const { return io_; }
  // A share (0..1) of training episodes starts grasped on one of `starts`, drawn from the
  // trainer's RNG: an episode is one of them with probability `share`, then a start uniformly
  // and a point on its path uniformly (0 to all of its actions replayed). Each start's grasp is
  // tried here, so a start the backend cannot grasp is refused before training. With share 0
  // (the default) Reset draws exactly what it always did.
  void set_grasped_starts(double share, std::vector<GraspedStart> starts);

 private:
  std::unique_ptr<RetractionTask> task_;
  NetworkIo io_;
  double grasped_share_ = 0;
  std::vector<GraspedStart> grasped_starts_;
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
  // The layout (split observations, joint actions) is read from the network's sizes.
  NetworkPolicy(Policy policy, bool greedy)
      : policy_(std::move(policy)), io_(NetworkIo::Of(policy_)), greedy_(greedy) {}
  std::string name() const override { return "network"; }
  void Reset(const RetractionTask&, std::uint64_t seed) override { rng_ = Rng(seed); }
  TaskAction Act(const RetractionTask& task) override;

 private:
  Policy policy_;
  NetworkIo io_;
  bool greedy_;
  Rng rng_{0};
};

// Records `episodes` episodes of a task policy from training starts drawn from `rng`, in the
// algorithms' in-memory form (branch indices, decision-time observations).
Demonstrations RecordTaskDemonstrations(RetractionEnvironment& env, TaskPolicy& policy,
                                        int episodes, Rng& rng);

}  // namespace rb
