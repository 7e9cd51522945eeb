#pragma once
// The physics of pulling: from where a policy grasps, does a straight pull to p_T slip (the grasp
// lost above slip_strain) or tear (tear_strain exceeded)? Each episode runs the policy from its
// start until the gripper closes (the same actions an evaluation with the same seed takes up to
// there), then pulls the tip straight to p_T (per axis the sign of the remaining difference, as
// the expert retracts) until p_T, a slip or max_pull_steps (`retractbench diagnose pulling`).
// It separates "the policy does not pull" from "pulling from there cannot work on this fat".
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

struct PullOptions {
  int max_pull_steps = 1000;  // pull steps after the grasp, [1, 1e6] (p_T is < 120 mm from any grasp)

  bool IsValid(std::string* why) const;
};

struct PullOutcome {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();        // m
  bool grasped = false;                                   // the policy closed the gripper
  int grasp_step = 0;                                     // the episode step it closed on
  Eigen::Vector3d grasp_point = Eigen::Vector3d::Zero();  // m, on the fat's mid-surface
  double grasp_to_attachment = 0;                         // top-view distance, m
  int pull_steps = 0;
  bool slipped = false;   // the grasp slipped during the pull
  bool tear = false;      // the largest strain of the episode exceeded tear_strain
  double peak_strain = 0; // the largest strain of the episode
  bool reached = false;   // p_T reached with the grasp held (a success)
};

// Runs the policy from `start` (seeded with `seed`) until it grasps or the episode's max_steps,
// then the straight pull.
PullOutcome PullFromGrasp(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                          std::uint64_t seed, const PullOptions& options = {});

// CSV: who,start_index,start_x_mm,start_y_mm,start_z_mm,grasped,grasp_step,grasp_x_mm,
// grasp_y_mm,grasp_z_mm,grasp_to_attachment_mm,pull_steps,slipped,tear,peak_strain,reached
// (grasp cells empty when it never grasped).
std::string PullCsvHeader();
std::string PullCsvRow(const std::string& who, int start_index, const PullOutcome& o);

}  // namespace rb
