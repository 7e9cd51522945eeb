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

std::vector<double> RetractionEnvironment::Reset(Rng& rng) {
  const Box& box = task_->scene().training_starts;
  Eigen::Vector3d start;
  // Rejection keeps starts out of kidney and tumour (the shipped box never meets them).
  for (int tries = 0;; ++tries) {
    for (int i = 0; i < 3; ++i) start[i] = rng.Uniform(box.min[i], box.max[i]);
    if (task_->Allowed(start)) break;
    if (tries > 1000) throw Error("training_starts: no allowed start found in the box");
  }
  const TaskState s = task_->Reset(start);
  return {s.begin(), s.end()};
}

StepResult RetractionEnvironment::Step(const std::vector<int>& actions) {
  if (actions.size() != 3) throw Error("retraction environment: expected 3 branch actions");
  const TaskStep t = task_->Step({BetaOfBranchIndex(actions[0]), BetaOfBranchIndex(actions[1]),
                                  BetaOfBranchIndex(actions[2])});
  StepResult r;
  r.observation.assign(t.state.begin(), t.state.end());
  r.reward = t.reward;
  r.terminal = t.terminal;
  r.truncated = t.truncated;
  return r;
}

TaskAction NetworkPolicy::Act(const RetractionTask& task) {
  const TaskState s = task.State();
  const std::vector<int> a = policy_.Act({s.begin(), s.end()}, rng_, greedy_);
  return {BetaOfBranchIndex(a[0]), BetaOfBranchIndex(a[1]), BetaOfBranchIndex(a[2])};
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
      const std::vector<int> idx = {BranchIndexOfBeta(a[0]), BranchIndexOfBeta(a[1]),
                                    BranchIndexOfBeta(a[2])};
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
