#include "retractbench/task/network_io.h"

#include <cmath>
#include <string>

#include "retractbench/common/error.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {

int JointIndexOfBranchIndices(int ix, int iy, int iz) {
  for (int i : {ix, iy, iz}) {
    if (i < 0 || i > 2) throw Error("branch index " + std::to_string(i) + " not in 0..2");
  }
  return 9 * ix + 3 * iy + iz;
}

std::array<int, 3> BranchIndicesOfJointIndex(int joint) {
  if (joint < 0 || joint > 26) throw Error("joint action index " + std::to_string(joint) + " not in 0..26");
  return {joint / 9, (joint / 3) % 3, joint % 3};
}

NetworkIo NetworkIo::Of(const Policy& policy) {
  NetworkIo io;
  const int n = policy.observation_size();
  const std::vector<int>& b = policy.branch_sizes();
  io.split = n == 24;
  io.joint = b == std::vector<int>{27};
  if ((n != 12 && n != 24) || (b != std::vector<int>{3, 3, 3} && !io.joint)) {
    std::string sizes;
    for (int s : b) sizes += (sizes.empty() ? "" : ", ") + std::to_string(s);
    throw Error("expected a retraction policy (12 or 24 observations; branches {3, 3, 3} or {27}), got " +
                std::to_string(n) + " observations and branches {" + sizes + "}");
  }
  return io;
}

std::vector<double> NetworkIo::Observation(const TaskState& s) const {
  if (!split) return {s.begin(), s.end()};
  // g is exactly 0 or 1, so each half is s or zeros.
  const bool grasped = s[11] != 0;
  std::vector<double> o(24, 0.0);
  std::copy(s.begin(), s.end(), o.begin() + (grasped ? 12 : 0));
  return o;
}

TaskAction NetworkIo::Action(const std::vector<int>& indices) const {
  if (joint) {
    if (indices.size() != 1) throw Error("retraction environment: expected 1 joint action");
    const std::array<int, 3> b = BranchIndicesOfJointIndex(indices[0]);
    return {BetaOfBranchIndex(b[0]), BetaOfBranchIndex(b[1]), BetaOfBranchIndex(b[2])};
  }
  if (indices.size() != 3) throw Error("retraction environment: expected 3 branch actions");
  return {BetaOfBranchIndex(indices[0]), BetaOfBranchIndex(indices[1]), BetaOfBranchIndex(indices[2])};
}

std::vector<int> NetworkIo::Indices(const TaskAction& a) const {
  const int ix = BranchIndexOfBeta(a[0]), iy = BranchIndexOfBeta(a[1]), iz = BranchIndexOfBeta(a[2]);
  if (joint) return {JointIndexOfBranchIndices(ix, iy, iz)};
  return {ix, iy, iz};
}

std::array<double, 9> NetworkIo::AxisProbabilities(const std::vector<double>& p) const {
  std::array<double, 9> axis{};
  if (p.size() != (joint ? 27u : 9u)) {
    throw Error("expected " + std::to_string(joint ? 27 : 9) + " action probabilities, got " +
                std::to_string(p.size()));
  }
  if (!joint) {
    std::copy(p.begin(), p.end(), axis.begin());
    return axis;
  }
  for (int k = 0; k < 27; ++k) {
    const std::array<int, 3> b = BranchIndicesOfJointIndex(k);
    for (int a = 0; a < 3; ++a) axis[3 * a + b[a]] += p[k];
  }
  return axis;
}

double NetworkIo::Entropy(const std::vector<double>& p) const {
  double h = 0;
  for (double v : p) {
    if (v > 0) h -= v * std::log(v);
  }
  return h;
}

}  // namespace rb
