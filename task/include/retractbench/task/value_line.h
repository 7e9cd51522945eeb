#pragma once
// What a trained agent believes along the retraction it never makes: its critic's values (each
// reward signal's head) and its policy's action distribution at points on the straight line from
// a park point to p_T, with the gripper closed (`retractbench diagnose value-line`,
// docs/formats.md). Read from the networks alone (no sampling, no physics), so it is exact and
// the same on every run. If V rises towards p_T while the policy does not move there, the critic
// knows what the actor has not learned; if V is flat or falls, the critic does not know either.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "retractbench/algorithms/value_heads.h"
#include "retractbench/backends/scene.h"

namespace rb {

struct ValueLineOptions {
  int points = 41;  // points on the line, both ends included, [2, 10000]

  bool IsValid(std::string* why) const;
};

struct ValueLinePoint {
  double fraction = 0;                                      // 0 at the park point, 1 at p_T
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();            // m
  double to_target = 0;                                     // |tip - p_T|, m
  std::vector<double> values;                               // per signal (ValueHeads order)
  std::array<double, 9> axis_probabilities{};               // per axis: beta 0, -1, +1
  std::vector<double> joint_probabilities;                  // the 27-way policy's; else empty
  double entropy = 0;                                       // of the joint action, nats
  Eigen::Vector3d expected_move = Eigen::Vector3d::Zero();  // E[tip motion] per step, m
  double cos_to_target = 0;                                 // NaN where it expects to stand still
};

// The line from `from` (m) to the scene's p_T, grasped; throws rb::Error if the options are out
// of range or the heads are not a retraction policy's.
std::vector<ValueLinePoint> ComputeValueLine(const ValueHeads& heads, const Scene& scene,
                                             const Eigen::Vector3d& from, const ValueLineOptions& options = {});

// CSV header for `heads`' signals and layout: checkpoint_step,fraction,x_mm,y_mm,z_mm,
// to_target_mm,V_<signal>...,px_0,px_m,px_p,py_0,py_m,py_p,pz_0,pz_m,pz_p[,pj_0..pj_26],entropy,
// dx_mm,dy_mm,dz_mm,cos_to_target (p<axis>_0/m/p: the probability of no motion, -1, +1).
std::string ValueLineCsvHeader(const ValueHeads& heads);
// One row per point, the checkpoint's step first.
std::string ValueLineCsvRows(std::int64_t step, const std::vector<ValueLinePoint>& line);

}  // namespace rb
