// xpbd-specific physics checks (the conformance suite checks what every backend must do).
#include <gtest/gtest.h>

#include <memory>

#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

class XpbdTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<Scene>(LoadScene(DefaultScenePath()));
    backend_ = MakeBackend("xpbd", *scene_);
  }
  static void TearDownTestSuite() {
    backend_.reset();
    scene_.reset();
  }
  void SetUp() override { backend_->Restore(backend_->rest_state()); }
  static std::unique_ptr<Scene> scene_;
  static std::unique_ptr<TissueBackend> backend_;
};
std::unique_ptr<Scene> XpbdTest::scene_;
std::unique_ptr<TissueBackend> XpbdTest::backend_;

TEST_F(XpbdTest, RestLiesOnKidneyWithoutPenetratingMoreThanOneMillimetre) {
  const auto& x = backend_->positions();
  Ellipsoid shrunk = scene_->kidney;
  shrunk.semi_axes.array() -= 1e-3;
  int touching = 0;
  for (const auto& p : x) {
    EXPECT_GE(shrunk.Level(p), 1.0) << p.transpose() * 1e3;
    EXPECT_GE((p - scene_->tumour.centre).norm(), scene_->tumour.radius - 1e-3);
    Ellipsoid grown = scene_->kidney;
    grown.semi_axes.array() += 3e-3;
    touching += grown.Level(p) < 1.0;
  }
  // It lies on the kidney: most of the flap is within 3 mm of its surface.
  EXPECT_GT(touching, backend_->lattice().size() / 3);
}

TEST_F(XpbdTest, PinnedEdgeDoesNotMoveAndRestIsAtRest) {
  const FlapLattice& L = backend_->lattice();
  const auto& x = backend_->positions();
  for (int i : L.pinned) EXPECT_EQ(x[i], L.draped[i]);
  // At rest the flap is still, not jittering: stepping with no input, its kinetic energy stays
  // below 1e-15 J (one node at 0.2 mm/s would be 7e-13 J; measured ~1e-31 J) and no node drifts
  // 1 um from the rest shape. With Bullet's own contact pass resting nodes crept outward and
  // snapped back at 50-90 mm/s (docs/backends.md); this guards the position-based contacts.
  for (int k = 0; k < 200; ++k) {
    backend_->Step(Eigen::Vector3d::Zero());
    ASSERT_LT(backend_->KineticEnergy(), 1e-15) << "step " << k;
  }
  for (int i = 0; i < L.size(); ++i) {
    EXPECT_LT((backend_->positions()[i] - backend_->rest_state().x[i]).norm(), 1e-6);
  }
  for (int i : L.pinned) EXPECT_EQ(backend_->positions()[i], L.draped[i]);
}

TEST_F(XpbdTest, RestStrainIsSmall) {
  EXPECT_LT(MaxStrain(backend_->lattice(), backend_->positions()), 0.1);
}

TEST_F(XpbdTest, GraspedNodesFollowTheTipExactly) {
  const auto& x = backend_->positions();
  const FlapLattice& L = backend_->lattice();
  const int node = L.Index(L.nx / 2, L.ny / 2);
  Eigen::Vector3d tip = x[node] + Eigen::Vector3d(0, 0, 2e-3);
  const Eigen::Vector3d offset = x[node] - tip;
  backend_->Grasp({node}, tip);
  for (int k = 0; k < 40; ++k) {
    tip += Eigen::Vector3d(-0.5e-3, 0, 0.5e-3);
    backend_->Step(tip);
    EXPECT_LT((backend_->positions()[node] - (tip + offset)).norm(), 1e-12);
  }
  EXPECT_GT(MaxStrain(L, backend_->positions()), 0.01);
}

TEST_F(XpbdTest, SaveRestoreContinuesBitForBit) {
  const FlapLattice& L = backend_->lattice();
  const int node = L.Index(L.nx * 2 / 3, L.ny / 2);
  Eigen::Vector3d tip = backend_->positions()[node] + Eigen::Vector3d(0, 0, 2e-3);
  backend_->Grasp({node}, tip);
  auto drive = [&](int steps) {
    for (int k = 0; k < steps; ++k) {
      tip += Eigen::Vector3d(-0.5e-3, 0.25e-3, 0.5e-3);
      backend_->Step(tip);
    }
  };
  drive(30);
  const TissueState mid = backend_->Save();
  const Eigen::Vector3d tip_mid = tip;
  drive(30);
  const std::vector<Eigen::Vector3d> first = backend_->positions();
  backend_->Restore(mid);
  tip = tip_mid;
  drive(30);
  EXPECT_EQ(backend_->positions(), first);
  EXPECT_EQ(backend_->grasped(), std::vector<int>{node});
}

TEST_F(XpbdTest, ParametersOutOfBoundsAreRefusedByName) {
  Parameters p(BackendParameterSpecs("xpbd"));
  try {
    p.Set("stretch_stiffness", 6000.0);  // above 5000 N/m
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("stretch_stiffness"), std::string::npos);
  }
  EXPECT_THROW(p.Set("no_such", 1.0), Error);
  EXPECT_THROW(MakeBackend("havok", *scene_), Error);
}

}  // namespace
}  // namespace rb
