#include "retractbench/demos/generate.h"

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool GenerateOptions::IsValid(std::string* why) const {
  std::string inner;
  const bool expert_ok = expert.IsValid(&inner);
  if (!expert_ok) *why = "expert." + inner;
  return valid::InRange(why, "count", count, 1, 1'000'000) &&
         valid::InRange(why, "attempts", attempts, 1, 1'000'000) && expert_ok;
}

RecordedEpisode RecordEpisode(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                              std::uint64_t seed) {
  RecordedEpisode episode;
  TaskState state = task.Reset(start);
  policy.Reset(task, seed);
  for (;;) {
    const TaskAction action = policy.Act(task);
    const TaskStep step = task.Step(action);
    episode.steps.push_back({state, action, step.reward, step.terminal});
    state = step.state;
    if (step.terminal || step.truncated) break;
  }
  return episode;
}

DemoSet GenerateDemos(RetractionTask& task, const GenerateOptions& options,
                      const std::string& generator, GenerateReport* report) {
  CheckValid(options, "demos generate");
  const Scene& scene = task.scene();
  DemoSet demos;
  demos.metadata = {scene.name, "scripted-human-like", generator, task.tissue().name(),
                    std::to_string(options.seed), {}};
  HumanLikeExpert expert(options.expert);
  GenerateReport local;
  for (int i = 0; i < options.count; ++i) {
    bool done = false;
    for (int attempt = 0; attempt < options.attempts && !done; ++attempt) {
      // One stream per (seed, episode, attempt): episode i does not depend on the count.
      const std::uint64_t key = MixSeed(
          MixSeed(options.seed) ^ (static_cast<std::uint64_t>(i) << 8 | attempt));
      Rng rng(MixSeed(key));
      const Box& box = scene.training_starts;
      const Eigen::Vector3d start(rng.Uniform(box.min.x(), box.max.x()),
                                  rng.Uniform(box.min.y(), box.max.y()),
                                  rng.Uniform(box.min.z(), box.max.z()));
      RecordedEpisode episode = RecordEpisode(task, expert, start, key);
      if (episode.success()) {
        demos.episodes.push_back(std::move(episode));
        done = true;
      } else {
        ++local.redrawn;
      }
    }
    if (!done) {
      throw Error("demos generate: episode " + std::to_string(i) + " failed " +
                  std::to_string(options.attempts) + " times on backend '" + task.tissue().name() + "'");
    }
  }
  if (report) *report = local;
  return demos;
}

}  // namespace rb
