#pragma once
// Forward kinematics of the da Vinci Research Kit PSM with the large needle driver: the
// modified (Craig) DH table of the dVRK's kinematic files (jhu-dvrk/sawIntuitiveResearchKit:
// share/kinematic/psm.json for joints 1-3, share/tool/LARGE_NEEDLE_DRIVER_400006.json for
// joints 4-6; SurRoL's surrol/robots/psm.py has the same values), per link
// T = Rx(alpha) Tx(a) Rz(theta) Tz(d), theta = q + offset for revolute and d = q + offset for
// prismatic joints, then the tooltip's rotation-only offset. The frame is the PSM's base at the
// remote centre of motion; metres and radians.
#include <Eigen/Geometry>
#include <array>

namespace rb {

struct DhLink {
  double alpha = 0;   // rad
  double a = 0;       // m
  double theta = 0;   // rad (constant part; the joint adds to it via offset)
  double d = 0;       // m
  double offset = 0;  // rad or m, added to the joint value
  bool prismatic = false;
};

using PsmJoints = std::array<double, 6>;  // q1, q2 (rad), q3 (m, insertion), q4..q6 (rad)

// The six links: outer yaw, outer pitch, insertion, roll, wrist pitch, wrist yaw.
std::array<DhLink, 6> PsmDhTable();

// Base (RCM) to tool tip. q = 0 puts the tip at (0, 0, 0.0065) m; insertion runs along -z.
Eigen::Isometry3d PsmForwardKinematics(const PsmJoints& q);

}  // namespace rb
