#include "retractbench/task/policy_field.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "retractbench/common/error.h"
#include "retractbench/task/network_io.h"
#include "retractbench/task/retraction_environment.h"
#include "retractbench/task/retraction_task.h"
#include "retractbench/common/validate.h"

namespace rb {

bool PolicyFieldOptions::IsValid(std::string* why) const {
  using valid::InRange;
  const bool sized = std::floor((x_max - x_min) / spacing + 1) * std::floor((z_max - z_min) / spacing + 1) <= 1e6;
  return InRange(why, "y", y, -1.0, 1.0) && InRange(why, "x_min", x_min, -1.0, 1.0) &&
         InRange(why, "x_max", x_max, x_min, 1.0) && InRange(why, "z_min", z_min, -1.0, 1.0) &&
         InRange(why, "z_max", z_max, z_min, 1.0) && valid::Positive(why, "spacing", spacing, 1.0) &&
         valid::That(why, sized, "spacing", "at most 10^6 grid points, got spacing " + valid::Shown(spacing));
}

std::vector<PolicyFieldPoint> ComputePolicyField(const Policy& policy, const Scene& scene,
                                                 const PolicyFieldOptions& o) {
  NetworkIo io;
  try {
    io = NetworkIo::Of(policy);
  } catch (const Error& e) {
    throw Error(std::string("policy field: ") + e.what());
  }
  CheckValid(o, "policy field");
  const int nx = static_cast<int>(std::floor((o.x_max - o.x_min) / o.spacing + 1e-9)) + 1;
  const int nz = static_cast<int>(std::floor((o.z_max - o.z_min) / o.spacing + 1e-9)) + 1;
  if (static_cast<long>(nx) * nz > 1000000) throw Error("policy field: more than 10^6 grid points");
  const double step = scene.task.step;
  std::vector<PolicyFieldPoint> field;
  for (bool grasped : {false, true}) {
    for (int iz = 0; iz < nz; ++iz) {
      for (int ix = 0; ix < nx; ++ix) {
        PolicyFieldPoint p;
        p.tip = {o.x_min + ix * o.spacing, o.y, o.z_min + iz * o.spacing};
        if (scene.kidney.Level(p.tip) < 1.0 || scene.tumour.Contains(p.tip)) continue;
        p.grasped = grasped;
        const std::vector<double> joint = policy.Probabilities(io.Observation(TaskStateAt(scene, p.tip, grasped)));
        const std::array<double, 9> probs = io.AxisProbabilities(joint);
        for (int b = 0; b < 3; ++b) {
          for (int i = 0; i < 3; ++i) p.expected_move[b] += probs[3 * b + i] * BetaOfBranchIndex(i) * step;
        }
        p.entropy = io.Entropy(joint);
        const Eigen::Vector3d goal = (grasped ? scene.target : scene.tumour.centre) - p.tip;
        const double norm = p.expected_move.norm() * goal.norm();
        // Below 1% of a step the direction is noise: call it standing still.
        p.cos_to_goal = p.expected_move.norm() > 0.01 * step && norm > 0
                            ? p.expected_move.dot(goal) / norm
                            : std::numeric_limits<double>::quiet_NaN();
        field.push_back(p);
      }
    }
  }
  return field;
}

std::string PolicyFieldCsv(const std::vector<PolicyFieldPoint>& field) {
  std::ostringstream out;
  out.precision(9);
  out << "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal\n";
  for (const PolicyFieldPoint& p : field) {
    const Eigen::Vector3d x = p.tip * 1e3, d = p.expected_move * 1e3;
    out << x.x() << ',' << x.y() << ',' << x.z() << ',' << int(p.grasped) << ',' << d.x() << ','
        << d.y() << ',' << d.z() << ',' << p.entropy << ',';
    if (std::isfinite(p.cos_to_goal)) out << p.cos_to_goal;
    out << '\n';
  }
  return out.str();
}

}  // namespace rb
