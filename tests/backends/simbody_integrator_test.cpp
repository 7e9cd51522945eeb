// The Simbody backend's default integrator (0) evaluates the flap's forces on the State's q and u
// without realising Simbody's stages; integrator 4 is the same semi-explicit Euler with the forces
// read from realize(Stage::Dynamics). They must agree to the bit, at rest (settle) and grasped.
#include <gtest/gtest.h>

#include "retractbench/backends/tissue.h"

namespace rb {
namespace {

TEST(SimbodyIntegrator, UnrealisedStepIsBitIdenticalToTheDynamicsStage) {
  const Scene scene = LoadScene(DefaultScenePath());
  Parameters p = LoadBackendParameters("simbody", DefaultParametersPath("simbody"));
  ASSERT_EQ(p.GetInt("integrator"), 0);
  auto direct = MakeBackend("simbody", scene, p);
  p.Set("integrator", 4);
  auto realised = MakeBackend("simbody", scene, p);

  auto expect_same = [&](const char* what) {
    const std::vector<Eigen::Vector3d>& a = direct->positions();
    const std::vector<Eigen::Vector3d>& b = realised->positions();
    ASSERT_EQ(a.size(), b.size());
    int differing = 0;
    for (size_t i = 0; i < a.size(); ++i) differing += (a[i].array() != b[i].array()).any();
    EXPECT_EQ(differing, 0) << what;
    EXPECT_EQ(direct->KineticEnergy(), realised->KineticEnergy()) << what;
  };
  expect_same("rest shapes");

  // Grasp the free node nearest the tumour (top view) and lift it 12 mm over 60 steps, then
  // release it for 30: contact, friction, bending and damping all act.
  const std::vector<Eigen::Vector3d>& x = direct->positions();
  int centre = -1;
  double best = 1e9;
  for (int i = 0; i < direct->lattice().size(); ++i) {
    const double d = (x[i] - scene.tumour.centre).head<2>().norm();
    if (!direct->lattice().is_pinned[i] && d < best) best = d, centre = i;
  }
  Eigen::Vector3d tip = x[centre];
  direct->Grasp({centre}, tip);
  realised->Grasp({centre}, tip);
  for (int s = 0; s < 60; ++s) {
    tip += Eigen::Vector3d(-0.05e-3, 0, 0.2e-3);
    direct->Step(tip);
    realised->Step(tip);
  }
  expect_same("after 60 grasped steps");
  direct->Release();
  realised->Release();
  for (int s = 0; s < 30; ++s) {
    direct->Step(tip);
    realised->Step(tip);
  }
  expect_same("after 30 released steps");
  EXPECT_GT(direct->KineticEnergy(), 0.0) << "the released flap should still be moving";
}

}  // namespace
}  // namespace rb
