#pragma once
// How a trained network sees the retraction task: the vector it reads and the action indices it
// writes. The shipped layout is the paper's: the 12-value state s and three branches of three
// actions (ML-Agents' branch index 0 -> beta 0, 1 -> -1, 2 -> +1 per axis). Two suite-variant
// options change it (docs/suite.md, "Variants"):
//   observation_split: [s (1 - g), s g], 24 values: the state in the first 12 with the gripper
//     open and in the last 12 with it closed (the other half zero), so the grasped phase gets
//     input weights of its own instead of sharing them with the approach through g alone;
//   joint actions: one branch of 27, index 9 i_x + 3 i_y + i_z of the three axes' branch indices
//     (index 0: no motion; 1: -z, 2: +z, 3: -y, ..., 26: +x +y +z).
// Training reads the layout from its environment, everything else (evaluation, episodes, the
// policy field, the diagnostics) from the checkpoint's network sizes (NetworkIo::Of(Policy)).
#include <array>
#include <vector>

#include "retractbench/algorithms/policy.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

// 9 i_x + 3 i_y + i_z for branch indices in 0..2 (rb::Error otherwise), and back.
int JointIndexOfBranchIndices(int ix, int iy, int iz);
std::array<int, 3> BranchIndicesOfJointIndex(int joint);

struct NetworkIo {
  bool split = false;  // observation [s (1 - g), s g] instead of s
  bool joint = false;  // one branch of 27 actions instead of three of 3

  // From a checkpoint's network: 12 or 24 inputs, branches {3, 3, 3} or {27}; throws rb::Error
  // naming the sizes for anything else (not a retraction policy).
  static NetworkIo Of(const Policy& policy);

  int observation_size() const { return split ? 24 : 12; }
  std::vector<int> branch_sizes() const { return joint ? std::vector<int>{27} : std::vector<int>{3, 3, 3}; }
  std::vector<double> Observation(const TaskState& state) const;
  // Branch indices (branch_sizes()) -> beta per axis; throws rb::Error on a wrong count or range.
  TaskAction Action(const std::vector<int>& indices) const;
  std::vector<int> Indices(const TaskAction& action) const;
  // Per axis the probabilities of branch indices 0, 1, 2 (beta 0, -1, +1), axis-major, from a
  // distribution as Policy::Probabilities returns it (the 27-way one marginalised).
  std::array<double, 9> AxisProbabilities(const std::vector<double>& probabilities) const;
  // The entropy of the joint action, nats: the sum of the branches' for three branches.
  double Entropy(const std::vector<double>& probabilities) const;
};

}  // namespace rb
