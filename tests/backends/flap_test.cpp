#include "retractbench/backends/flap.h"

#include <gtest/gtest.h>

#include <random>

#include "retractbench/common/error.h"

namespace rb {
namespace {

class FlapTest : public ::testing::Test {
 protected:
  Scene scene_ = LoadScene(DefaultScenePath());
};

TEST_F(FlapTest, TopologyMassAndPinnedEdge) {
  const FlapLattice L = MakeFlapLattice(scene_, 21, 21);
  EXPECT_EQ(L.size(), 441);
  EXPECT_EQ(L.triangles.size(), 2u * 20 * 20);
  EXPECT_EQ(L.pinned.size(), 21u);
  for (int i : L.pinned) EXPECT_DOUBLE_EQ(L.material[i].x(), -25e-3);
  double mass = 0;
  for (double m : L.mass) mass += m;
  EXPECT_NEAR(mass, scene_.fat.Mass(), 1e-12);
  // Links between two pinned nodes are left out: 20 of the 2 * 20 * 21 structural links.
  EXPECT_EQ(L.stretch.size(), 2u * 20 * 21 - 20);
  EXPECT_EQ(L.shear.size(), 2u * 20 * 20);
  EXPECT_EQ(L.bend.size(), 2u * 19 * 21 - 19);
  EXPECT_THROW(MakeFlapLattice(scene_, 1, 21), Error);
}

TEST_F(FlapTest, DrapedGuessIsUnstrainedAndClearOfKidneyAndTumour) {
  const FlapLattice L = MakeFlapLattice(scene_, 21, 21);
  EXPECT_DOUBLE_EQ(MaxStrain(L, L.draped), 0.0);
  for (const auto& p : L.draped) {
    EXPECT_GE(scene_.kidney.Level(p), 1.0);
    EXPECT_FALSE(scene_.tumour.Contains(p));
  }
}

TEST_F(FlapTest, StrainOfAStretchedLink) {
  const FlapLattice L = MakeFlapLattice(scene_, 5, 5);
  std::vector<Eigen::Vector3d> x = L.draped;
  const FlapLink& l = L.stretch[7];
  x[l.b] = x[l.a] + (x[l.b] - x[l.a]) * 1.5;
  EXPECT_NEAR(MaxStrain(L, x), 0.5, 1e-12);
  const auto per_node = NodeStrain(L, x);
  EXPECT_NEAR(per_node[l.b], 0.5, 1e-12);
}

TEST_F(FlapTest, ClosestPointOnTriangleRegions) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(ClosestPointOnTriangle({0.2, 0.2, 1}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_EQ(ClosestPointOnTriangle({-1, -1, 0}, a, b, c), a);
  EXPECT_EQ(ClosestPointOnTriangle({2, -1, 0}, a, b, c), b);
  EXPECT_TRUE(ClosestPointOnTriangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_EQ(ClosestPointOnTriangle({0.5, -2, 3}, a, b, c), Eigen::Vector3d(0.5, 0, 0));
}

TEST_F(FlapTest, GridDistanceEqualsBruteForce) {
  const FlapLattice L = MakeFlapLattice(scene_, 21, 21);
  const double reach = 6e-3;
  const SurfaceDistance grid(L, L.draped, reach);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-30e-3, 50e-3), uy(-35e-3, 35e-3), uz(0, 50e-3);
  int near = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : L.triangles) {
      const auto& x = L.draped;
      best = std::min(best, (ClosestPointOnTriangle(p, x[t[0]], x[t[1]], x[t[2]]) - p).norm());
    }
    const double d = grid.Query(p);
    if (best <= reach) {
      ++near;
      EXPECT_NEAR(d, best, 1e-12);
    } else {
      EXPECT_TRUE(std::isinf(d));
    }
  }
  EXPECT_GT(near, 50);
}

}  // namespace
}  // namespace rb
