#include "retractbench/backends/sheet_elasticity.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace rb {
namespace {

class SheetElasticityTest : public ::testing::Test {
 protected:
  Scene scene_ = LoadScene(DefaultScenePath());
  FlapLattice L_ = MakeFlapLattice(scene_, 11, 9);
  std::vector<BendingHinge> hinges_ = MakeBendingHinges(L_);

  // The draped shape, lifted and bent by a smooth field of a few millimetres.
  std::vector<Eigen::Vector3d> Deformed() const {
    std::vector<Eigen::Vector3d> x = L_.draped;
    for (int i = 0; i < L_.size(); ++i) {
      const double u = L_.material[i].x(), v = L_.material[i].y();
      x[i] += Eigen::Vector3d(0.001 * std::sin(40 * v), 0.0005 * u * 20, 0.004 * std::sin(50 * u) * std::cos(30 * v));
    }
    return x;
  }
  double Energy(const std::vector<Eigen::Vector3d>& x) const { return BendingEnergy(hinges_, 1e-4, x); }
};

TEST_F(SheetElasticityTest, HingesCoverFourDirectionsAndRestAtTheDrapedShape) {
  // Triples along x, y and both diagonals of an 11 x 9 lattice, centred on every node that has
  // both neighbours; the 7 y-triples on the pinned edge are left out.
  EXPECT_EQ(hinges_.size(), size_t(9 * 9 + 10 * 7 + 2 * 9 * 7));
  for (const BendingHinge& h : hinges_) {
    EXPECT_GT(h.weight, 0);
    EXPECT_NEAR(HingeValue(h, L_.draped), 0.0, 1e-15);
  }
  EXPECT_NEAR(Energy(L_.draped), 0.0, 1e-20);
}

TEST_F(SheetElasticityTest, BendingIsInvariantToRigidMotion) {
  const std::vector<Eigen::Vector3d> x = Deformed();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> xr(x.size());
  for (size_t i = 0; i < x.size(); ++i) xr[i] = R * x[i] + Eigen::Vector3d(0.01, -0.02, 0.03);
  const double e = Energy(x);
  EXPECT_GT(e, 0);
  EXPECT_NEAR(Energy(xr), e, 1e-12 * e);
}

// The forces are the exact gradient (conservative), so they also sum to zero and exert no net
// torque, as forces derived from a rigid-motion invariant energy must.
TEST_F(SheetElasticityTest, ForcesAreMinusTheGradientAndExertNoNetForceOrTorque) {
  const std::vector<Eigen::Vector3d> x = Deformed();
  std::vector<Eigen::Vector3d> f(L_.size(), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(AddBendingForces(hinges_, 1e-4, x, &f), Energy(x));
  Eigen::Vector3d total = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  double scale = 0;
  for (int i = 0; i < L_.size(); ++i) {
    total += f[i];
    torque += x[i].cross(f[i]);
    scale = std::max(scale, f[i].norm());
  }
  EXPECT_LT(total.norm(), 1e-12 * scale);
  EXPECT_LT(torque.norm(), 1e-12 * scale);
  // Central differences of the energy at nodes inside, on each border and at a corner (the
  // one-sided normals there), on every axis.
  const double h = 1e-7;
  for (int node : {0, 5, 12, 40, 57, 98, L_.Index(10, 4), L_.Index(10, 8), L_.Index(4, 8)}) {
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<Eigen::Vector3d> xp = x, xm = x;
      xp[node][axis] += h;
      xm[node][axis] -= h;
      const double fd = -(Energy(xp) - Energy(xm)) / (2 * h);
      EXPECT_NEAR(f[node][axis], fd, 1e-6 * scale + 1e-4 * std::abs(fd)) << "node " << node << " axis " << axis;
    }
  }
}

// AddBendingForces shares each node's normal among its hinges; it must sum to the per-hinge
// exact gradients of HingeValueAndGradient, including on the border (one-sided normals).
TEST_F(SheetElasticityTest, SharedNormalForcesEqualThePerHingeGradients) {
  const std::vector<Eigen::Vector3d> x = Deformed();
  const double rigidity = 1e-4;
  std::vector<Eigen::Vector3d> shared(L_.size(), Eigen::Vector3d::Zero());
  const double e = AddBendingForces(hinges_, rigidity, x, &shared);
  std::vector<Eigen::Vector3d> each(L_.size(), Eigen::Vector3d::Zero());
  double e_each = 0;
  HingeGradient g;
  for (const BendingHinge& h : hinges_) {
    const double k = rigidity * h.weight;
    const double c = HingeValueAndGradient(h, x, &g);
    for (int i = 0; i < g.count; ++i) each[g.node[i]] -= (k * c) * g.g[i];
    e_each += 0.5 * k * c * c;
  }
  EXPECT_DOUBLE_EQ(e, e_each);
  double scale = 0;
  for (const Eigen::Vector3d& fi : each) scale = std::max(scale, fi.norm());
  ASSERT_GT(scale, 0);
  for (int i = 0; i < L_.size(); ++i) {
    EXPECT_LT((shared[i] - each[i]).norm(), 1e-12 * scale) << "node " << i;
  }
}

// Where the sheet folds flat onto itself a node's tangents become parallel (m = 0): the normal
// fades to zero there instead of flipping, so energy and forces stay finite and continuous.
TEST_F(SheetElasticityTest, NormalsFadeInAFoldAndForcesStayFinite) {
  std::vector<Eigen::Vector3d> x = L_.draped;
  const int b = L_.Index(5, 4), l = L_.Index(4, 4), r = L_.Index(6, 4);
  x[r] = x[l];  // a fold: the node's x tangent vanishes
  std::vector<Eigen::Vector3d> f(L_.size(), Eigen::Vector3d::Zero());
  const double e = AddBendingForces(hinges_, 1e-4, x, &f);
  EXPECT_TRUE(std::isfinite(e));
  for (const auto& fi : f) ASSERT_TRUE(fi.allFinite());
  std::vector<Eigen::Vector3d> n;
  HingeNormals(hinges_, x, &n);
  for (size_t i = 0; i < hinges_.size(); ++i) {
    if (hinges_[i].b == b) {
      EXPECT_LT(n[i].norm(), 1e-12);
    }
  }
  // Approaching the fold, the energy tends to its value in the fold.
  std::vector<Eigen::Vector3d> near = x;
  near[r] += 1e-9 * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(Energy(near), Energy(x), 1e-6 * Energy(x));
  // And in the flat sheet the normals have unit length (the fade does not soften bending there).
  std::vector<Eigen::Vector3d> flat = L_.material;
  HingeNormals(hinges_, flat, &n);
  for (const Eigen::Vector3d& ni : n) EXPECT_NEAR(ni.norm(), 1.0, 1e-12);
}

// An XPBD step minimises the incremental potential sum_i m_i |x_i - x0_i|^2 / (2 dt^2) + E(x)
// (Macklin et al. 2016); from a strained start, its sweeps must bring that potential and the
// elastic energy well down, and leave pinned nodes where they are.
TEST_F(SheetElasticityTest, XpbdSweepsLowerTheIncrementalPotentialAndKeepPinnedNodes) {
  const std::vector<Eigen::Vector3d> start = Deformed();
  const double dt = 1.0 / 240, rigidity = 2e-4;
  std::vector<double> w(L_.size());
  for (int i = 0; i < L_.size(); ++i) w[i] = L_.is_pinned[i] ? 0 : 1 / L_.mass[i];
  const std::vector<SheetSpring> springs = MakeSheetSprings(L_, 200, 70);
  EXPECT_EQ(springs.size(), L_.stretch.size() + L_.shear.size());
  auto elastic = [&](const std::vector<Eigen::Vector3d>& y) {
    double e = 0;
    for (const SheetSpring& sp : springs) e += 0.5 * sp.k * std::pow((y[sp.a] - y[sp.b]).norm() - sp.rest, 2);
    return e + BendingEnergy(hinges_, rigidity, y);
  };
  auto potential = [&](const std::vector<Eigen::Vector3d>& y) {
    double inertia = 0;
    for (int i = 0; i < L_.size(); ++i) inertia += 0.5 * L_.mass[i] * (y[i] - start[i]).squaredNorm() / (dt * dt);
    return inertia + elastic(y);
  };
  std::vector<Eigen::Vector3d> n;
  HingeNormals(hinges_, start, &n);  // held for the step, as the xpbd backend does
  std::vector<Eigen::Vector3d> x = start;
  std::vector<double> ls, lh;
  for (int it = 0; it < 30; ++it) {
    ProjectSprings(springs, dt, w, &ls, &x);
    ProjectBending(hinges_, rigidity, dt, w, n, &lh, &x);
  }
  EXPECT_LT(potential(x), 0.5 * potential(start));
  EXPECT_LT(elastic(x), 0.2 * elastic(start));
  for (int i : L_.pinned) EXPECT_EQ(x[i], start[i]);
  // A nearly massless-stiffness sheet (huge compliance) does not move in one step.
  x = start;
  lh.clear();
  ProjectBending(hinges_, 1e-12, dt, w, n, &lh, &x);
  double moved = 0;
  for (int i = 0; i < L_.size(); ++i) moved = std::max(moved, (x[i] - start[i]).norm());
  EXPECT_LT(moved, 1e-9);
}

TEST_F(SheetElasticityTest, BorderLinksCarryHalfTheMaterial) {
  const std::vector<SheetSpring> springs = MakeSheetSprings(L_, 100, 30);
  int border = 0;
  for (size_t i = 0; i < L_.stretch.size(); ++i) {
    const FlapLink& l = L_.stretch[i];
    const int ay = l.a / L_.nx, by = l.b / L_.nx;
    const bool on_edge = ay == by && (ay == 0 || ay == L_.ny - 1);
    EXPECT_DOUBLE_EQ(springs[i].k, on_edge ? 50 : (LinkShare(L_, l) * 100));
    border += LinkShare(L_, l) < 1;
  }
  // The two y edges have nx - 1 links each, the free x edge ny - 1 (the pinned edge's links are
  // left out of the lattice).
  EXPECT_EQ(border, 2 * (L_.nx - 1) + (L_.ny - 1));
}

}  // namespace
}  // namespace rb
