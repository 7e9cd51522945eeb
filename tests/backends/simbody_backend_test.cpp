// The Simbody backend's own promises, beyond the conformance suite: a grasped node is where its
// prescribed Motion puts it (tip + offset, to the bit), Simbody's error-controlled integrator
// agrees with the fixed-step one, and a fixed step beyond the stability bound is refused naming
// the parameter.
#include <gtest/gtest.h>

#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

Parameters Shipped() { return LoadBackendParameters("simbody", DefaultParametersPath("simbody")); }

// The free node nearest (top view) to the tumour and its neighbours within the capture radius.
std::vector<int> GraspNodes(const TissueBackend& t, const Scene& scene, int* centre) {
  const std::vector<Eigen::Vector3d>& x = t.positions();
  double best = 1e9;
  for (int i = 0; i < t.lattice().size(); ++i) {
    const double d = (x[i] - scene.tumour.centre).head<2>().norm();
    if (!t.lattice().is_pinned[i] && d < best) best = d, *centre = i;
  }
  std::vector<int> nodes;
  for (int i = 0; i < t.lattice().size(); ++i) {
    if (!t.lattice().is_pinned[i] && (x[i] - x[*centre]).norm() <= scene.task.capture_radius) {
      nodes.push_back(i);
    }
  }
  return nodes;
}

TEST(SimbodyBackend, GraspedNodesAreExactlyAtTipPlusOffset) {
  const Scene scene = LoadScene(DefaultScenePath());
  auto t = MakeBackend("simbody", scene, Shipped());
  int centre = 0;
  const std::vector<int> nodes = GraspNodes(*t, scene, &centre);
  ASSERT_GE(nodes.size(), 2u) << "the capture radius should take the centre and a neighbour";
  Eigen::Vector3d tip = t->positions()[centre] + Eigen::Vector3d(0, 0, 0.5e-3);
  std::vector<Eigen::Vector3d> offset;
  for (int i : nodes) offset.push_back(t->positions()[i] - tip);
  t->Grasp(nodes, tip);
  for (int s = 0; s < 30; ++s) {
    tip += Eigen::Vector3d(-0.3e-3, 0.1e-3, 0.4e-3);
    t->Step(tip);
    for (size_t k = 0; k < nodes.size(); ++k) {
      const Eigen::Vector3d want = tip + offset[k];
      ASSERT_TRUE((t->positions()[nodes[k]].array() == want.array()).all())
          << "step " << s << " node " << nodes[k] << " is "
          << (t->positions()[nodes[k]] - want).norm() << " m off tip + offset";
    }
  }
}

// RungeKuttaMerson with error control (accuracy 1e-5 m) and the fixed-step semi-explicit Euler
// integrate the same forces: after a 30-step lift they agree within a small fraction of the lift.
TEST(SimbodyBackend, ErrorControlledIntegratorAgreesWithTheFixedStep) {
  const Scene scene = LoadScene(DefaultScenePath());
  Parameters p = Shipped();
  auto fixed = MakeBackend("simbody", scene, p);
  p.Set("integrator", 2);
  p.Set("accuracy", 1e-5);
  auto rk = MakeBackend("simbody", scene, p);
  double rest_gap = 0;
  for (int i = 0; i < fixed->lattice().size(); ++i) {
    rest_gap = std::max(rest_gap, (fixed->positions()[i] - rk->positions()[i]).norm());
  }
  EXPECT_LT(rest_gap, 0.3e-3) << "the two rest shapes differ by " << rest_gap * 1e3 << " mm";
  int centre = 0;
  const std::vector<int> nodes = GraspNodes(*fixed, scene, &centre);
  Eigen::Vector3d tip = fixed->positions()[centre];
  fixed->Grasp(nodes, tip);
  rk->Grasp(nodes, tip);
  for (int s = 0; s < 30; ++s) {
    tip += Eigen::Vector3d(0, 0, 0.5e-3);
    fixed->Step(tip);
    rk->Step(tip);
  }
  double gap = 0;
  for (int i = 0; i < fixed->lattice().size(); ++i) {
    gap = std::max(gap, (fixed->positions()[i] - rk->positions()[i]).norm());
  }
  EXPECT_LT(gap, 0.5e-3) << "after a 15 mm lift the integrators differ by " << gap * 1e3 << " mm";
}

TEST(SimbodyBackend, RefusesAFixedStepBeyondTheStabilityBound) {
  Parameters p = Shipped();
  p.Set("substeps", 1);
  try {
    MakeBackend("simbody", LoadScene(DefaultScenePath()), p);
    ADD_FAILURE() << "one substep of 1/240 s was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("parameter 'substeps'"), std::string::npos) << what;
    EXPECT_NE(what.find("expected substeps >= "), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rb
