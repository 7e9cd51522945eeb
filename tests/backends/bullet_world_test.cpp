// The Bullet world the xpbd and bullet backends share (backends/bullet_world.h), beyond what the
// conformance suite sees through the two backends: the contact pass meets kidney then tumour in
// every Bullet step, a collider's bound lets through the points near it and keeps out points
// beyond its reach, grasps skip pinned nodes, and bad options and nodes are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bullet_world.h"
#include "retractbench/backends/geometry.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

const Scene& TestScene() {
  static const Scene s = LoadScene(DefaultScenePath());
  return s;
}

struct Recorded {
  std::vector<BulletCollider> colliders;  // in the order the contact pass met them
  int solves = 0;
};

// A world whose contact pass only records the colliders and whose solve only counts its calls.
std::unique_ptr<BulletWorld> RecordingWorld(const FlapLattice& lattice,
                                            const BulletWorldOptions& options, Recorded* r) {
  auto world = std::make_unique<BulletWorld>(
      TestScene(), lattice, options,
      [r](btSoftBody*, const BulletCollider& c, const btCollisionObjectWrapper&) {
        r->colliders.push_back(c);
      },
      [r](btSoftBody*, btScalar) { ++r->solves; });
  world->AddFlap(world->NewFlap(lattice.draped, 1.5e-3));
  world->Release();
  return world;
}

TEST(BulletWorld, ContactPassMeetsKidneyThenTumourInEveryBulletStepAndThenTheSolve) {
  const FlapLattice lattice = MakeFlapLattice(TestScene(), 7, 7);
  Recorded r;
  auto world = RecordingWorld(lattice, BulletWorldOptions{}, &r);
  world->Step(Eigen::Vector3d::Zero(), 3, 1.0 / 240);
  ASSERT_EQ(r.colliders.size(), 6u);
  EXPECT_EQ(r.solves, 3);
  for (size_t k = 0; k < r.colliders.size(); ++k) {
    const Eigen::Vector3d at = Ei(r.colliders[k].body->getWorldTransform().getOrigin());
    EXPECT_EQ(at, k % 2 == 0 ? TestScene().kidney.centre : TestScene().tumour.centre) << k;
  }
  // Nothing solved the contacts: the free nodes fell freely, the pinned ones stayed.
  for (int i = 0; i < lattice.size(); ++i) {
    const double z = world->flap()->m_nodes[i].m_x.z();
    if (lattice.is_pinned[i]) {
      EXPECT_EQ(z, lattice.draped[i].z());
    } else {
      EXPECT_LT(z, lattice.draped[i].z());
    }
  }
}

// Points at exactly distance d outside a surface (the surface point plus d along its normal) for
// d up to `kept` (m) pass the bound; points on the axes beyond `reach` (m) do not.
void ExpectBoundKeeps(const BulletCollider& c, const Ellipsoid& e, double kept, double reach) {
  int checked = 0;
  for (int it = 0; it <= 24; ++it) {
    const double theta = M_PI * it / 24;
    for (int ip = 0; ip < 48; ++ip) {
      const double phi = 2 * M_PI * ip / 48;
      const Eigen::Vector3d u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      const Eigen::Vector3d y = e.centre + e.semi_axes.cwiseProduct(u);
      const Eigen::Vector3d n =
          (y - e.centre).cwiseQuotient(e.semi_axes.cwiseProduct(e.semi_axes)).normalized();
      for (double d : {0.0, 0.5 * kept, kept}) {
        const Eigen::Vector3d p = y + d * n;
        ASSERT_NEAR(SignedDistance(e, p), d, 1e-9);
        EXPECT_TRUE(c.MayTouch(Bt(p))) << "theta " << theta << " phi " << phi << " d " << d;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 25 * 48 * 3);
  // Along each axis the grown bound is exactly the reach away: beyond it, nothing is tested.
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d p = e.centre;
    p[a] += e.semi_axes[a] + 1.01 * reach;
    EXPECT_FALSE(c.MayTouch(Bt(p))) << "axis " << a;
  }
}

TEST(BulletWorld, BoundsLetThroughPointsNearTheSurfaceAndKeepOutPointsBeyondTheReach) {
  const FlapLattice lattice = MakeFlapLattice(TestScene(), 7, 7);
  BulletWorldOptions options;
  options.reach = 5e-3;
  Recorded r;
  auto world = RecordingWorld(lattice, options, &r);
  world->Step(Eigen::Vector3d::Zero(), 1, 1.0 / 240);
  ASSERT_EQ(r.colliders.size(), 2u);
  // The grown ellipsoid is not the kidney's offset surface: on its flanks it passes closer than the
  // reach (down to 0.934 of it for this kidney and a reach of 4-5.5 mm, bullet_world.h).
  ExpectBoundKeeps(r.colliders[0], TestScene().kidney, 0.9 * options.reach, options.reach);
  // A sphere grown by the reach is its offset surface.
  Ellipsoid tumour;
  tumour.centre = TestScene().tumour.centre;
  tumour.semi_axes = Eigen::Vector3d::Constant(TestScene().tumour.radius);
  ExpectBoundKeeps(r.colliders[1], tumour, 0.999 * options.reach, options.reach);
}

TEST(BulletWorld, GraspSkipsPinnedNodesFixesTheGraspedOnesAndRefusesNodesOutOfRange) {
  const FlapLattice lattice = MakeFlapLattice(TestScene(), 7, 7);
  Recorded r;
  auto world = RecordingWorld(lattice, BulletWorldOptions{}, &r);
  const int pinned = lattice.pinned.front();
  const int free = lattice.size() - 1;
  ASSERT_FALSE(lattice.is_pinned[free]);
  world->Grasp({pinned, free}, Eigen::Vector3d::Zero(), "probe");
  EXPECT_EQ(world->grasped(), std::vector<int>{free});
  EXPECT_EQ(world->flap()->m_nodes[free].m_im, 0);
  EXPECT_EQ(world->Save().offsets, std::vector<Eigen::Vector3d>{lattice.draped[free]});
  world->Release();
  EXPECT_EQ(world->flap()->m_nodes[free].m_im, 1 / lattice.mass[free]);
  testing::ExpectError([&] { world->Grasp({lattice.size()}, Eigen::Vector3d::Zero(), "probe"); },
                       {"probe: grasp of a node out of range"}, "node out of range");
}

TEST(BulletWorld, RefusesBadOptionsNamingTheField) {
  const FlapLattice lattice = MakeFlapLattice(TestScene(), 7, 7);
  Recorded r;
  BulletWorldOptions no_voxel;
  no_voxel.sdf_voxel = 0;
  testing::ExpectError([&] { RecordingWorld(lattice, no_voxel, &r); }, {"sdf_voxel", "> 0"},
                       "no voxel");
  BulletWorldOptions negative_reach;
  negative_reach.reach = -1e-3;
  testing::ExpectError([&] { RecordingWorld(lattice, negative_reach, &r); }, {"reach", "[0, 1]"},
                       "negative reach");
}

}  // namespace
}  // namespace rb
