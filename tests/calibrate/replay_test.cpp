#include "retractbench/calibrate/replay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/calibrate/phantom.h"

namespace rb {
namespace {

// The shipped protocol's layout and grasp points, with every position at the origin.
PhantomMeasurements Protocol() {
  const PhantomProtocol p = DefaultPhantomProtocol(LoadScene(DefaultScenePath()));
  PhantomMeasurements m;
  m.layout = p.markers;
  m.rest.assign(m.layout.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector2d& point : p.grasp_points) {
    GraspTrial t;
    t.point = point;
    for (int k = 0; k < p.steps; ++k) {
      t.displacement.emplace_back(0, 0, 0);
      t.markers.emplace_back(m.layout.size(), Eigen::Vector3d::Zero());
    }
    m.grasps.push_back(t);
  }
  return m;
}

TEST(VisibleMarkers, HidesOneMarkerPerGraspPointOfTheShippedProtocol) {
  const PhantomMeasurements m = Protocol();
  const std::vector<char> visible = VisibleMarkers(m, 6.0);
  ASSERT_EQ(visible.size(), MeasuredPositions(m).size());
  for (size_t i = 0; i < m.rest.size(); ++i) EXPECT_TRUE(visible[i]) << "rest markers are never hidden";
  int hidden = 0;
  for (char v : visible) hidden += !v;
  EXPECT_EQ(hidden, 4 * 4);  // (10, 0), (25, 12.5), (40, -25), (-5, -12.5) mm, at each of 4 steps
  EXPECT_EQ(VisibleMarkers(m, 0.0), std::vector<char>(visible.size(), 1));
}

TEST(VisibleMarkers, CompareMarkersIgnoresHiddenPositions) {
  const PhantomMeasurements m = Protocol();
  const std::vector<char> visible = VisibleMarkers(m, 6.0);
  MarkerPositions sim = MeasuredPositions(m);
  for (size_t i = 0; i < sim.size(); ++i) {
    if (!visible[i]) sim[i].z() += 0.1;  // 100 mm off, but hidden
  }
  const size_t first_grasp = m.rest.size();
  sim[first_grasp].z() += 3e-3;  // one visible position 3 mm off (marker 0 is far from (15, 0))
  ASSERT_TRUE(visible[first_grasp]);
  const MarkerErrors e = CompareMarkers(m, sim, visible);
  EXPECT_DOUBLE_EQ(e.rest_mm, 0.0);
  const int in_first_grasp = 4 * 25 - 4;
  EXPECT_NEAR(e.per_grasp_mm[0], 3.0 / std::sqrt(in_first_grasp), 1e-9);
  EXPECT_DOUBLE_EQ(e.per_grasp_mm[1], 0.0);
  EXPECT_NEAR(e.overall_mm, 3.0 / std::sqrt(25 + 4 * 96), 1e-9);
  // Without occlusion the hidden 100 mm errors dominate.
  EXPECT_GT(CompareMarkers(m, sim, VisibleMarkers(m, 0.0)).overall_mm, 10.0);
}

}  // namespace
}  // namespace rb
