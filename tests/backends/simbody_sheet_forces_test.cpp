// The Simbody backend's vectorised forces (backends/simbody/sheet_forces.h) against a direct
// per-link, per-hinge evaluation, and against the gradient of their own potential energy.
#include "simbody/sheet_forces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "retractbench/backends/sheet_elasticity.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

class SheetForcesTest : public ::testing::Test {
 protected:
  SheetForcesTest() {
    index_.assign(L_.size(), -1);
    int k = 0;
    for (int i = 0; i < L_.size(); ++i) {
      if (!L_.is_pinned[i]) index_[i] = 3 * k++;
    }
    q_.assign(3 * k, 0.0);
    u_.assign(3 * k, 0.0);
    // The draped shape, lifted and bent by a few millimetres, with a smooth velocity field.
    for (int i = 0; i < L_.size(); ++i) {
      const double s = L_.material[i].x(), t = L_.material[i].y();
      x_.push_back(L_.draped[i]);
      v_.push_back(Eigen::Vector3d::Zero());
      if (index_[i] < 0) continue;
      x_[i] += Eigen::Vector3d(0.001 * std::sin(40 * t), 0.01 * s, 0.004 * std::sin(50 * s) * std::cos(30 * t));
      v_[i] = Eigen::Vector3d(0.02 * std::cos(30 * t), -0.01, 0.03 * std::sin(40 * s));
      for (int j = 0; j < 3; ++j) {
        q_[index_[i] + j] = x_[i][j];
        u_[index_[i] + j] = v_[i][j];
      }
    }
  }

  static SheetForceOptions Options() {
    SheetForceOptions o;
    o.stretch_stiffness = 80;
    o.shear_stiffness = 25;
    o.bend_stiffness = 3;
    o.link_damping = 0.002;
    o.plate_bending = 1e-4;
    o.friction = 0.8;
    o.slip_speed = 5e-3;
    o.contact_offset = 1.5e-3;
    o.max_friction_rate = 1000;
    return o;
  }

  Scene scene_ = LoadScene(DefaultScenePath());
  FlapLattice L_ = MakeFlapLattice(scene_, 11, 9);
  std::vector<int> index_;
  std::vector<double> q_, u_;
  std::vector<Eigen::Vector3d> x_, v_;
};

// The elastic forces are the springs' (elastic and damping, border links at half) and the
// hinges' (AddBendingForces), evaluated link by link.
TEST_F(SheetForcesTest, EqualTheDirectPerLinkAndPerHingeSum) {
  const SheetForceOptions o = Options();
  SheetForces forces(L_, scene_, o);
  forces.SetIndex(index_);
  std::vector<double> f(q_.size(), 0.0);
  forces.AddElasticForces(q_.data(), u_.data(), f.data());

  std::vector<Eigen::Vector3d> ref(L_.size(), Eigen::Vector3d::Zero());
  AddBendingForces(MakeBendingHinges(L_), o.plate_bending, x_, &ref);
  auto springs = [&](const std::vector<FlapLink>& links, double k, double c) {
    for (const FlapLink& l : links) {
      const Eigen::Vector3d d = x_[l.b] - x_[l.a];
      const double len = d.norm(), w = LinkShare(L_, l);
      const double t = w * k * (1 - l.rest / len) + w * c * (v_[l.b] - v_[l.a]).dot(d) / (len * len);
      ref[l.a] += t * d;
      ref[l.b] -= t * d;
    }
  };
  springs(L_.stretch, o.stretch_stiffness, o.link_damping);
  springs(L_.shear, o.shear_stiffness, o.link_damping);
  springs(L_.bend, o.bend_stiffness, 0);
  double scale = 0;
  for (int i = 0; i < L_.size(); ++i) {
    if (index_[i] >= 0) scale = std::max(scale, ref[i].norm());
  }
  ASSERT_GT(scale, 0);
  for (int i = 0; i < L_.size(); ++i) {
    if (index_[i] < 0) continue;
    const Eigen::Vector3d fi(f[index_[i]], f[index_[i] + 1], f[index_[i] + 2]);
    EXPECT_LT((fi - ref[i]).norm(), 1e-12 * scale) << "node " << i;
  }
}

// At zero velocity (no damping, no friction) each group's force is minus the gradient of its
// potential energy.
TEST_F(SheetForcesTest, AreMinusTheGradientOfThePotential) {
  SheetForceOptions o = Options();
  o.contact_stiffness = 60;
  o.contact_damping = 0.01;
  SheetForces forces(L_, scene_, o);
  forces.SetIndex(index_);
  std::vector<double> f(q_.size(), 0.0);
  forces.AddElasticForces(q_.data(), nullptr, f.data());
  std::vector<double> contact(q_.size(), 0.0);
  forces.AddContactForces(q_.data(), nullptr, contact.data());
  double touching = 0;
  for (size_t k = 0; k < f.size(); ++k) {
    touching = std::max(touching, std::abs(contact[k]));
    f[k] += contact[k];
  }
  ASSERT_GT(touching, 0) << "the test shape should touch kidney or tumour";
  auto energy = [&](const std::vector<double>& q) {
    return forces.ElasticEnergy(q.data()) + forces.ContactEnergy(q.data());
  };
  double scale = 0;
  for (double fi : f) scale = std::max(scale, std::abs(fi));
  const double h = 1e-8;
  for (int node : {L_.Index(1, 0), L_.Index(5, 4), L_.Index(10, 8), L_.Index(3, 7), L_.Index(9, 1)}) {
    for (int j = 0; j < 3; ++j) {
      std::vector<double> qp = q_, qm = q_;
      qp[index_[node] + j] += h;
      qm[index_[node] + j] -= h;
      const double fd = -(energy(qp) - energy(qm)) / (2 * h);
      EXPECT_NEAR(f[index_[node] + j], fd, 1e-6 * scale + 1e-5 * std::abs(fd))
          << "node " << node << " axis " << j;
    }
  }
}

TEST_F(SheetForcesTest, RefuseANegativeOrNonFiniteOptionNamingIt) {
  SheetForceOptions o = Options();
  o.friction = -0.1;
  try {
    SheetForces forces(L_, scene_, o);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Simbody sheet forces: friction: expected"), std::string::npos) << e.what();
  }
  o = Options();
  o.plate_bending = std::nan("");
  EXPECT_THROW(SheetForces(L_, scene_, o), Error);
}

}  // namespace
}  // namespace rb
