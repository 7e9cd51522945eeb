#pragma once
// Scripted policies for the retraction task: the expert (over the tumour, down, grasp, retract
// to p_T), the attachment policy (straight down from the start: it grasps where it starts, as a
// PPO policy that learned only the approach does near the attachment), and uniform random.
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "retractbench/task/retraction_task.h"

namespace rb {

// Something that acts on the retraction task (scripted here; a trained network through the suite).
// Named TaskPolicy to keep it apart from algorithms' rb::Policy, the network policy.
class TaskPolicy {
 public:
  virtual ~TaskPolicy() = default;
  virtual std::string name() const = 0;
  virtual void Reset(const RetractionTask& task, std::uint64_t seed) = 0;
  virtual TaskAction Act(const RetractionTask& task) = 0;
};

// One action that moves toward `goal`: per axis the sign of the difference, 0 within half a step.
TaskAction TowardAction(const Eigen::Vector3d& from, const Eigen::Vector3d& goal, double step);

struct ExpertOptions {
  double hover_clearance = 8e-3;  // m above the tumour's top at which the expert travels

  bool IsValid(std::string* why) const;
};

class ExpertPolicy final : public TaskPolicy {
 public:
  explicit ExpertPolicy(ExpertOptions options = {});  // throws if !options.IsValid()
  std::string name() const override { return "expert"; }
  void Reset(const RetractionTask&, std::uint64_t) override {}
  TaskAction Act(const RetractionTask& task) override;

 private:
  ExpertOptions options_;
};

class AttachmentPolicy final : public TaskPolicy {
 public:
  std::string name() const override { return "attachment"; }
  void Reset(const RetractionTask&, std::uint64_t) override {}
  TaskAction Act(const RetractionTask& task) override;
};

class RandomPolicy final : public TaskPolicy {
 public:
  std::string name() const override { return "random"; }
  void Reset(const RetractionTask&, std::uint64_t seed) override { rng_.seed(seed); }
  TaskAction Act(const RetractionTask& task) override;

 private:
  std::mt19937_64 rng_{0};  // mt19937_64's sequence is fixed by the standard
};

// "expert" | "attachment" | "random"; throws rb::Error naming the choices otherwise.
std::unique_ptr<TaskPolicy> MakeScriptedPolicy(const std::string& name);

}  // namespace rb
