#include "retractbench/demos/psm_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rb {
namespace {

Eigen::Vector3d Tip(const PsmJoints& q) { return PsmForwardKinematics(q).translation(); }

// Hand computation for q = 0 (modified DH, T = Rx(alpha) Tx(a) Rz(theta) Tz(d)): the wrist-yaw
// link's a = 0.0091 along x5, turned by Rz(-pi/2) and Rx(-pi/2), lies along +z4; roll adds
// d = 0.4162 along z; insertion's offset -0.4318 gives z3 = -0.0065; Rx(pi/2) Rz(-pi/2)
// Rx(-pi/2) Rz(pi/2) Rx(pi/2) then map z3 to -z0: the tip is at (0, 0, +0.0065) m.
TEST(PsmKinematicsTest, ZeroJointsPutTheTipJustAboveTheRcm) {
  EXPECT_LT((Tip({0, 0, 0, 0, 0, 0}) - Eigen::Vector3d(0, 0, 0.0065)).norm(), 1e-12);
}

// Insertion slides along the shaft: z = 0.0065 - q3.
TEST(PsmKinematicsTest, InsertionRunsAlongMinusZ) {
  EXPECT_LT((Tip({0, 0, 0.12, 0, 0, 0}) - Eigen::Vector3d(0, 0, -0.1135)).norm(), 1e-12);
}

// Joint 1 turns about z1 = Rx(pi/2) z = -y of the base; +90 degrees about -y takes -z to +x.
TEST(PsmKinematicsTest, NinetyDegreesOfOuterYawSwingsTheShaftToPlusX) {
  EXPECT_LT((Tip({M_PI / 2, 0, 0.12, 0, 0, 0}) - Eigen::Vector3d(0.1135, 0, 0)).norm(), 1e-12);
}

// Joint 2 turns about z2 = Rx(pi/2) Rz(pi/2) Rx(-pi/2) z = -x of the base at q1 = 0: +90 degrees
// about -x takes -z to -y (so the probe below, with q2 = -0.1, has y > 0).
TEST(PsmKinematicsTest, NinetyDegreesOfOuterPitchSwingsTheShaftToMinusY) {
  EXPECT_LT((Tip({0, M_PI / 2, 0.12, 0, 0, 0}) - Eigen::Vector3d(0, -0.1135, 0)).norm(), 1e-12);
}

// The roll joint turns the shaft about itself: with the wrist straight, no tip motion.
TEST(PsmKinematicsTest, RollAloneDoesNotMoveTheTip) {
  EXPECT_LT((Tip({0.2, -0.1, 0.1, 1.0, 0, 0}) - Tip({0.2, -0.1, 0.1, 0, 0, 0})).norm(), 1e-12);
}

// A golden vector from a separate, throw-away implementation of the same DH table (not kept
// in the repository); agreement to 0.1 mm.
TEST(PsmKinematicsTest, MatchesTheReferenceProbe) {
  EXPECT_LT((Tip({0.2, -0.1, 0.12, 0, 0, 0}) - Eigen::Vector3d(0.0224, 0.0113, -0.1107)).norm(), 1e-4);
}

TEST(PsmKinematicsTest, OrientationIsARotation) {
  const Eigen::Matrix3d r = PsmForwardKinematics({0.3, 0.2, 0.1, 0.5, 0.4, -0.3}).linear();
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace rb
