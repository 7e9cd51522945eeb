#include "retractbench/task/retraction_environment.h"

#include "retractbench/common/error.h"

namespace rb {

int BetaOfBranchIndex(int index) {
  static constexpr int kBeta[3] = {0, -1, 1};
  if (index < 0 || index > 2) throw Error("branch index " + std::to_string(index) + " not in 0..2");
  return kBeta[index];
}

int BranchIndexOfBeta(int beta) {
  if (beta < -1 || beta > 1) throw Error("beta " + std::to_string(beta) + " not in -1..1");
  return beta == 0 ? 0 : (beta < 0 ? 1 : 2);
}

RetractionEnvironment::RetractionEnvironment(std::unique_ptr<RetractionTask> task)
    : task_(std::move(task)) {
  if (!task_) throw Error("retraction environment: no task");
}

std::unique_ptr<RetractionEnvironment> MakeRetractionEnvironment(const Scene& scene,
                                                                 const std::string& backend) {
  return std::make_unique<RetractionEnvironment>(
      std::make_unique<RetractionTask>(scene, MakeBackend(backend, scene)));
}

std::unique_ptr<RetractionEnvironment> MakeRetractionEnvironment(const Scene& scene,
                                                                 const std::string& backend,
                                                                 const Parameters& parameters) {
  return std::make_unique<RetractionEnvironment>(
      std::make_unique<RetractionTask>(scene, MakeBackend(backend, scene, parameters)));
}

void RetractionEnvironment::set_grasped_starts(double share, std::vector<GraspedStart> starts) {
  if (!(share >= 0 && share <= 1)) throw Error("grasped_start_share: expected a number in [0, 1]");
  if (share > 0 && starts.empty()) throw Error("grasped_start_share: no grasped starts (no demonstration grasps)");
  for (size_t i = 0; i < starts.size(); ++i) {
    try {
      task_->ResetGrasped(starts[i].tip, {});
    } catch (const Error& e) {
      throw Error("grasped start " + std::to_string(i) + ": " + e.what());
    }
  }
  grasped_share_ = share;
  grasped_starts_ = std::move(starts);
}

std::vector<double> RetractionEnvironment::Reset(Rng& rng) {
  if (grasped_share_ > 0 && rng.Chance(grasped_share_)) {
    const GraspedStart& g = grasped_starts_[rng.UniformInt(grasped_starts_.size())];
    const std::uint64_t k = rng.UniformInt(g.path.size() + 1);
    const std::vector<TaskAction> path(g.path.begin(), g.path.begin() + static_cast<std::ptrdiff_t>(k));
    return io_.Observation(task_->ResetGrasped(g.tip, path));
  }
  const Box& box = task_->scene().training_starts;
  Eigen::Vector3d start;
  // Rejection keeps starts out of kidney and tumour (the shipped box never meets them).
  for (int tries = 0;; ++tries) {
    for (int i = 0; i < 3; ++i) start[i] = rng.Uniform(box.min[i], box.max[i]);
    if (task_->Allowed(start)) break;
    if (tries > 1000) throw Error("training_starts: no allowed start found in the box");
  }
  return io_.Observation(task_->Reset(start));
}

StepResult RetractionEnvironment::Step(const std::vector<int>& actions) {
  const TaskStep t = task_->Step(io_.Action(actions));
  StepResult r;
  r.observation = io_.Observation(t.state);
  r.reward = t.reward;
  r.terminal = t.terminal;
  r.truncated = t.truncated;
  return r;
}

TaskAction NetworkPolicy::Act(const RetractionTask& task) {
  return io_.Action(policy_.Act(io_.Observation(task.State()), rng_, greedy_));
}

Demonstrations RecordTaskDemonstrations(RetractionEnvironment& env, TaskPolicy& policy,
                                        int episodes, Rng& rng) {
  Demonstrations d;
  d.observation_size = env.observation_size();
  d.branch_sizes = env.branch_sizes();
  for (int e = 0; e < episodes; ++e) {
    DemoEpisode ep;
    std::vector<double> obs = env.Reset(rng);
    policy.Reset(env.task(), rng.Next());
    for (;;) {
      const TaskAction a = policy.Act(env.task());
      const std::vector<int> idx = env.network_io().Indices(a);
      const StepResult r = env.Step(idx);
      ep.Append(obs, idx, r);
      obs = r.observation;
      if (r.terminal || r.truncated) break;
    }
    d.episodes.push_back(std::move(ep));
  }
  return d;
}

}  // namespace rb
