#pragma once
// What a trained policy does where: its expected tip motion on a vertical x-z slice of the
// workspace, with the gripper open or closed. The action probabilities are read from the policy
// (no sampling), so the field is exact and the same on every run. It shows, for example, whether
// a policy that has grasped the fat moves towards p_T from points above the grasp, or falls back
// on its approach behaviour there (docs/RESULTS.md).
#include <string>
#include <Eigen/Core>
#include <vector>

#include "retractbench/algorithms/policy.h"
#include "retractbench/backends/scene.h"

namespace rb {

struct PolicyFieldOptions {
  double y = 0;                    // the slice's y, m
  double x_min = -30e-3, x_max = 50e-3;  // x range, m (default: the training starts' x)
  double z_min = 20e-3, z_max = 70e-3;   // z range, m (default: kidney top to above p_T)
  double spacing = 2.5e-3;         // grid spacing in x and z, m

  bool IsValid(std::string* why) const;
};

struct PolicyFieldPoint {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();            // m
  bool grasped = false;                                     // the gripper state fed in
  Eigen::Vector3d expected_move = Eigen::Vector3d::Zero();  // E[tip motion] per step, m
  double entropy = 0;                                       // of the joint action, nats
  // Cosine between the expected move and the direction to the reward's goal (q before the
  // grasp, p_T after it); NaN where the policy expects to stand still.
  double cos_to_goal = 0;
};

// The field at every grid point outside kidney and tumour, for grasped = false and true (grid
// order: grasped, then z, then x). Throws rb::Error if the policy is not a retraction policy
// (NetworkIo::Of: 12 or 24 observations, three branches of 3 or one of 27 actions) or the
// options are out of range.
std::vector<PolicyFieldPoint> ComputePolicyField(const Policy& policy, const Scene& scene,
                                                 const PolicyFieldOptions& options = {});

// One CSV row per point: x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal.
std::string PolicyFieldCsv(const std::vector<PolicyFieldPoint>& field);

}  // namespace rb
