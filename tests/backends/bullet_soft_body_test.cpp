// The bullet backend (Bullet's classic soft-body solver, backends/bullet/soft_body_tissue.h)
// beyond the conformance suite: its resting flap is still (the creep of Bullet's rigid-contact
// pass is cured by its settings, not hidden), and its Bullet parameters reach Bullet.
#include <gtest/gtest.h>

#include <algorithm>

#include "retractbench/backends/tissue.h"

namespace rb {
namespace {

const Scene& TestScene() {
  static const Scene s = LoadScene(DefaultScenePath());
  return s;
}

Parameters Shipped() { return LoadBackendParameters("bullet", DefaultParametersPath("bullet")); }

struct RestMotion {
  double max_speed = 0;  // m/s, any free node at any step
  double max_drift = 0;  // m, from the rest state
};

// Steps the settled flap `steps` times with nothing grasped.
RestMotion StepAtRest(TissueBackend& t, int steps) {
  RestMotion m;
  for (int s = 0; s < steps; ++s) {
    t.Step(Eigen::Vector3d::Zero());
    const TissueState state = t.Save();
    for (const Eigen::Vector3d& v : state.v) m.max_speed = std::max(m.max_speed, v.norm());
  }
  for (int i = 0; i < t.lattice().size(); ++i) {
    m.max_drift = std::max(m.max_drift, (t.positions()[i] - t.rest_state().x[i]).norm());
  }
  return m;
}

// Links before contacts, one pass per Bullet step and kKHR = 0: every node, not only the mean,
// stays still. (With kKHR = 0.1 nodes creep out to where their contact is lost and fall back,
// below; the conformance suite's bound is on the mean speed, 1 mm/s.)
TEST(BulletSoftBody, RestingNodesStayStill) {
  auto t = MakeBackend("bullet", TestScene(), Shipped());
  const RestMotion m = StepAtRest(*t, 200);
  EXPECT_LT(m.max_speed, 1e-4) << "a resting node moved at " << m.max_speed * 1e3 << " mm/s";
  EXPECT_LT(m.max_drift, 1e-5) << "a resting node drifted " << m.max_drift * 1e3 << " mm";
}

// Why kKHR stays 0: Bullet's contact pass pushes a node out by kKHR times its depth at the
// predicted position, so a resting node rises until its predicted position leaves the margin,
// finds no contact, falls for a Bullet step (g dt = 10 mm/s at 4 Bullet steps per env step) and
// starts again.
TEST(BulletSoftBody, ContactHardnessAboveZeroMakesRestingNodesCreepAndFall) {
  Parameters p = Shipped();
  p.Set("kkhr", 0.1);
  auto t = MakeBackend("bullet", TestScene(), p);
  const RestMotion m = StepAtRest(*t, 200);
  EXPECT_GT(m.max_speed, 5e-3) << "with kKHR 0.1 the resting nodes were expected to jitter";
}

// The link materials' kLST reach Bullet's solver: softer structural and shear links stretch
// more in the same retraction.
TEST(BulletSoftBody, SofterLinksStretchMore) {
  auto strain_after_retraction = [](double klst) {
    Parameters p = Shipped();
    p.Set("klst_stretch", klst);
    p.Set("klst_shear", klst);
    auto t = MakeBackend("bullet", TestScene(), p);
    const Scene& sc = TestScene();
    int centre = -1;
    double best = 1e9;
    for (int i = 0; i < t->lattice().size(); ++i) {
      const double d = (t->positions()[i] - sc.tumour.centre).head<2>().norm();
      if (!t->lattice().is_pinned[i] && d < best) best = d, centre = i;
    }
    Eigen::Vector3d tip = t->positions()[centre];
    t->Grasp({centre}, tip);
    for (int s = 0; s < 60; ++s) {
      tip += Eigen::Vector3d(0, 0, sc.task.step);  // straight up, 30 mm
      t->Step(tip);
    }
    return MaxStrain(t->lattice(), t->positions());
  };
  EXPECT_GT(strain_after_retraction(0.05), 1.2 * strain_after_retraction(0.5));
}

}  // namespace
}  // namespace rb
