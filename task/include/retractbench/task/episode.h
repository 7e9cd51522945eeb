#pragma once
// Runs one episode of a policy from a start and summarises it (the `episode` command's JSON).
#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>

#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

struct EpisodeResult {
  std::string backend, policy;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // m
  int steps = 0;
  bool success = false;
  bool grasped = false;                     // grasped at some point
  std::optional<Eigen::Vector3d> grasp_point;  // m
  double grasp_to_tumour = NAN;             // horizontal distance, m
  double grasp_to_attachment = NAN;         // top-view distance to the attachment line, m
  double episode_return = 0;
  double max_strain = 0;
  bool tear = false;
  double exposure = NAN;                    // TE at success; NaN when not measured
};

// `on_step` (optional) sees the task after every step, e.g. to record frames.
EpisodeResult RunEpisode(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                         std::uint64_t seed,
                         const std::function<void(const RetractionTask&)>& on_step = {});

// Records an episode step by step (pass Recorder() as RunEpisode's on_step); Csv() has one row
// per step: step,x_mm,y_mm,z_mm,grasped,reward,to_tumour_mm,to_target_mm,max_strain, the tip
// and gripper after the step and the reward the step earned.
class EpisodeTrace {
 public:
  void Record(const RetractionTask& task);
  std::function<void(const RetractionTask&)> Recorder() {
    return [this](const RetractionTask& t) { Record(t); };
  }
  int rows() const { return rows_; }
  const std::string& Csv() const { return csv_; }

 private:
  std::string csv_ = "step,x_mm,y_mm,z_mm,grasped,reward,to_tumour_mm,to_target_mm,max_strain\n";
  int rows_ = 0;
};

// Field names and units as the `episode --json` object of docs/formats.md (lengths in mm).
nlohmann::json ToJson(const EpisodeResult& r);

}  // namespace rb
