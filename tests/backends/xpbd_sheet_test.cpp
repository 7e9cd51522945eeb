// The xpbd backend's fast XPBD solve (backends/xpbd/xpbd_sheet.h) against the reference
// sweeps of sheet_elasticity.h: the constraints are the same, only their order (graph-coloured)
// and layout differ, so both must converge to nearly the same implicit-Euler step (the minimiser
// of sum_i m_i |x_i - x0_i|^2 / (2 dt^2) + E(x) with the hinge normals held fixed). Not exactly
// the same: XPBD moves the nodes along each constraint's gradient where it was evaluated, so its
// fixed point depends a little on the order (here 0.8% of the step's motion).
#include <gtest/gtest.h>

#include <cmath>

#include "xpbd/xpbd_sheet.h"
#include "retractbench/backends/sheet_elasticity.h"

namespace rb {
namespace {

TEST(XpbdSheet, ConvergesToTheReferenceSweepsSolutionAndKeepsKinematicNodes) {
  const Scene scene = LoadScene(DefaultScenePath());
  const FlapLattice L = MakeFlapLattice(scene, 21, 21);
  const std::vector<BendingHinge> hinges = MakeBendingHinges(L);
  const std::vector<SheetSpring> springs = MakeSheetSprings(L, 60, 15);
  const double rigidity = 7e-5, dt = 1.0 / 1920;  // one substep of the shipped 8
  std::vector<double> w(L.size());
  for (int i = 0; i < L.size(); ++i) w[i] = L.is_pinned[i] ? 0 : 1 / L.mass[i];
  w[L.Index(10, 10)] = 0;  // a grasped node
  std::vector<Eigen::Vector3d> start = L.draped;
  for (int i = 0; i < L.size(); ++i) {
    const double u = L.material[i].x(), v = L.material[i].y();
    if (w[i] > 0) start[i] += Eigen::Vector3d(0.3e-3 * std::sin(60 * v), 0.2e-3 * u * 10, 1e-3 * std::sin(70 * u) * std::cos(40 * v));
  }
  std::vector<Eigen::Vector3d> normals;
  HingeNormals(hinges, start, &normals);
  std::vector<Eigen::Vector3d> reference = start;
  std::vector<double> ls, lh;
  for (int it = 0; it < 600; ++it) {
    ProjectSprings(springs, dt, w, &ls, &reference, it % 2 == 1);
    ProjectBending(hinges, rigidity, dt, w, normals, &lh, &reference, it % 2 == 1);
  }
  XpbdSheet sheet(springs, hinges, L.size(), rigidity);
  sheet.Prepare(dt, w);
  sheet.BeginStep();
  sheet.UpdateNormals(start);
  std::vector<Eigen::Vector3d> fast = start;
  double first = 0;
  for (int it = 0; it < 600; ++it) {
    sheet.Sweep(&fast, it % 2 == 1);
    if (it == 0) {
      for (int i = 0; i < L.size(); ++i) first = std::max(first, (fast[i] - reference[i]).norm());
    }
  }
  double moved = 0, differ = 0;
  for (int i = 0; i < L.size(); ++i) {
    moved = std::max(moved, (reference[i] - start[i]).norm());
    differ = std::max(differ, (fast[i] - reference[i]).norm());
    if (w[i] == 0) {
      EXPECT_EQ(fast[i], start[i]) << "kinematic node " << i;
    }
  }
  EXPECT_GT(moved, 1e-4);  // the step does something (m)
  EXPECT_LT(differ, 0.02 * moved) << "max node distance after 600 sweeps, m";
  EXPECT_GT(first, 10 * differ) << "after one sweep the two must still differ";
}

}  // namespace
}  // namespace rb
