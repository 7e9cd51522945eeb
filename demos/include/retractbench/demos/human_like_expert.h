#pragma once
// A scripted expert with a teleoperator's imperfections, for demonstrations: from its start it
// moves over a grasp point near the tumour along a smooth curved path (a cubic Bezier with a
// random sideways bulge) with slow hand tremor, pauses now and then, overshoots the hover point
// and corrects, descends until the gripper closes, then retracts to p_T along another curve.
// The tip follows a continuous "hand" position through the task's discrete actions (per axis,
// toward the hand when it is more than half a step away). Every plan ends at a point the task
// accepts, and after `fallback_after_steps` the policy acts like rb::ExpertPolicy, so every
// episode succeeds. Deterministic for a seed on every platform.
#include <string>
#include <Eigen/Core>
#include <vector>

#include "retractbench/task/policies.h"
#include "retractbench/common/random.h"

namespace rb {

struct HumanLikeExpertOptions {
  double grasp_radius = 6e-3;        // m: grasp targets uniform over this disc around q (top view)
  double hover_min = 6e-3;           // m above the fat's top over the tumour, lowest hover
  double hover_max = 14e-3;          // m, highest hover
  double speed_min = 0.30e-3;        // m per step: the hand's peak speed along a path, lowest
  double speed_max = 0.50e-3;        // m per step, highest
  double descent_speed_min = 0.15e-3;  // m per step: slower near the tissue
  double descent_speed_max = 0.30e-3;  // m per step
  double bend = 0.3;                 // largest sideways bulge of a path, fraction of its length
  double overshoot_min = 1e-3;       // m past the hover point before correcting
  double overshoot_max = 3.5e-3;     // m
  double tremor = 0.4e-3;            // m: standard deviation of the hand's slow wander per axis
  double tremor_steps = 25;          // steps: correlation time of the wander
  double hesitation_rate = 1.0 / 150;  // chance per moving step to pause
  int hesitation_min_steps = 5;      // steps: shortest pause
  int hesitation_max_steps = 30;     // steps: longest pause (>= hesitation_min_steps)
  int fallback_after_steps = 1800;   // then act like ExpertPolicy (the limit is 2500)

  bool IsValid(std::string* why) const;
};

class HumanLikeExpert final : public TaskPolicy {
 public:
  // Throws rb::Error naming the field if !options.IsValid().
  explicit HumanLikeExpert(HumanLikeExpertOptions options = {});
  std::string name() const override { return "human-like-expert"; }
  // Plans the approach from task.tip(); call after RetractionTask::Reset.
  void Reset(const RetractionTask& task, std::uint64_t seed) override;
  TaskAction Act(const RetractionTask& task) override;

  // The planned grasp target (top view, with the descent's z end), m.
  const Eigen::Vector3d& grasp_target() const { return grasp_target_; }

 private:
  // A path the hand follows at a bell-shaped speed (slow at both ends).
  struct Path {
    std::vector<Eigen::Vector3d> points;
    std::vector<double> arc;  // cumulative length, m
    double peak_speed = 0;    // m per step
    double tremor = 1;        // scale of the wander on this path
    int pause_after = 0;      // steps to hold at the end before the next path
  };
  Path Bezier(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
              const Eigen::Vector3d& p3, double peak_speed) const;
  Path Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double peak_speed) const;
  Eigen::Vector3d PointAt(const Path& path, double s) const;
  void PlanRetraction(const RetractionTask& task);
  void AdvanceHand(const RetractionTask& task);

  HumanLikeExpertOptions options_;
  Rng rng_{MixSeed(0)};
  ExpertPolicy fallback_;
  std::vector<Path> paths_;
  std::size_t current_ = 0;
  double s_ = 0;             // arc position on the current path, m
  int hold_ = 0;             // steps left in a pause
  bool retracting_ = false;
  Eigen::Vector3d hand_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wander_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d grasp_target_ = Eigen::Vector3d::Zero();
};

}  // namespace rb
