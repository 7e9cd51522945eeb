// The backend conformance suite: the contract of rb::TissueBackend (tissue.h) checked on every
// registered backend. It is instantiated over rb::BackendNames(), so registering a backend in
// backends/registry.cpp adds it here with no edit (docs/backends.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "retractbench/backends/geometry.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

// Bounds of the contract, in SI units.
constexpr double kMaxPenetration = 1e-3;   // m: no node deeper than this in kidney or tumour
constexpr double kTipTolerance = 0.5e-3;   // m: grasped node vs tip + offset
// Rest: the free nodes' mean speed below 1 mm/s, i.e. KE < 0.5 * M * (1 mm/s)^2.
constexpr double kRestSpeed = 1e-3;        // m/s

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  static const Scene& scene() {
    static const Scene s = LoadScene(DefaultScenePath());
    return s;
  }
  // A fresh, settled backend with its shipped parameters.
  std::unique_ptr<TissueBackend> Make() const { return MakeBackend(GetParam(), scene()); }

  static double FreeMass(const TissueBackend& t) {
    double m = 0;
    const FlapLattice& L = t.lattice();
    for (int i = 0; i < L.size(); ++i) m += L.is_pinned[i] ? 0 : L.mass[i];
    return m;
  }
  static double RestKineticEnergyBound(const TissueBackend& t) {
    return 0.5 * FreeMass(t) * kRestSpeed * kRestSpeed;
  }

  // The nodes within the capture radius of the node nearest (top view) to the tumour, and that
  // node's index: the grasp of a retraction that exposes the tumour.
  static std::vector<int> GraspNodes(const TissueBackend& t, int* centre_out) {
    const std::vector<Eigen::Vector3d>& x = t.positions();
    int centre = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < t.lattice().size(); ++i) {
      const double d = (x[i] - scene().tumour.centre).head<2>().norm();
      if (!t.lattice().is_pinned[i] && d < best) best = d, centre = i;
    }
    std::vector<int> nodes;
    for (int i = 0; i < t.lattice().size(); ++i) {
      if (!t.lattice().is_pinned[i] && (x[i] - x[centre]).norm() <= scene().task.capture_radius) {
        nodes.push_back(i);
      }
    }
    *centre_out = centre;
    return nodes;
  }

  // One env step of the tip toward the scene target, at most the task's step per axis.
  static Eigen::Vector3d TowardTarget(const Eigen::Vector3d& tip) {
    const Eigen::Vector3d d = scene().target - tip;
    return tip + d.cwiseMax(-scene().task.step).cwiseMin(scene().task.step);
  }

  // Grasps above the tumour and retracts toward the target for `steps` env steps.
  static void Retract(TissueBackend& t, int steps) {
    int centre = 0;
    const std::vector<int> nodes = GraspNodes(t, &centre);
    Eigen::Vector3d tip = t.positions()[centre];
    t.Grasp(nodes, tip);
    for (int s = 0; s < steps; ++s) {
      tip = TowardTarget(tip);
      t.Step(tip);
    }
  }

  static void ExpectBitIdentical(const std::vector<Eigen::Vector3d>& a,
                                 const std::vector<Eigen::Vector3d>& b, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    int differing = 0;
    for (size_t i = 0; i < a.size(); ++i) differing += (a[i].array() != b[i].array()).any();
    EXPECT_EQ(differing, 0) << what << ": " << differing << " of " << a.size()
                            << " node positions differ";
  }
};

TEST_P(Conformance, RestsOnKidneyAndTumourWithoutPenetration) {
  auto t = Make();
  double deepest = std::numeric_limits<double>::infinity();
  int worst = -1;
  for (int i = 0; i < t->lattice().size(); ++i) {
    const Eigen::Vector3d& p = t->positions()[i];
    const double d = std::min(SignedDistance(scene().kidney, p), SignedDistance(scene().tumour, p));
    if (d < deepest) deepest = d, worst = i;
  }
  EXPECT_GT(deepest, -kMaxPenetration)
      << "node " << worst << " is " << -deepest * 1e3 << " mm inside the kidney or tumour";
  // Resting on, not floating above: the flap is draped over the tumour, so some node is close.
  EXPECT_LT(deepest, 5e-3) << "no node within 5 mm of kidney or tumour: the flap floats";
}

TEST_P(Conformance, RestStateIsAtRest) {
  auto t = Make();
  EXPECT_LT(t->KineticEnergy(), RestKineticEnergyBound(*t));
  EXPECT_TRUE(t->grasped().empty());
  EXPECT_EQ(t->rest_state().x.size(), size_t(t->lattice().size()));
  ExpectBitIdentical(t->positions(), t->rest_state().x, "positions after Settle vs rest_state()");
}

TEST_P(Conformance, PinnedNodesStayExactlyFixed) {
  auto t = Make();
  const FlapLattice& L = t->lattice();
  ASSERT_FALSE(L.pinned.empty());
  for (int i : L.pinned) {
    EXPECT_TRUE((t->positions()[i].array() == L.draped[i].array()).all())
        << "pinned node " << i << " moved during settling";
  }
  Retract(*t, 60);
  for (int i : L.pinned) {
    EXPECT_TRUE((t->positions()[i].array() == L.draped[i].array()).all())
        << "pinned node " << i << " moved during a retraction";
  }
  // Grasping a pinned node is ignored: the attachment is not a handle.
  t->Release();
  t->Grasp({L.pinned.front()}, t->positions()[L.pinned.front()]);
  EXPECT_TRUE(t->grasped().empty());
}

TEST_P(Conformance, GraspedNodesFollowTheTip) {
  auto t = Make();
  int centre = 0;
  const std::vector<int> nodes = GraspNodes(*t, &centre);
  ASSERT_GE(nodes.size(), 1u);
  Eigen::Vector3d tip = t->positions()[centre] + Eigen::Vector3d(0, 0, 1e-3);
  t->Grasp(nodes, tip);
  ASSERT_EQ(t->grasped(), nodes);
  std::vector<Eigen::Vector3d> offset;
  for (int i : nodes) offset.push_back(t->positions()[i] - tip);
  double worst = 0;
  for (int s = 0; s < 150; ++s) {
    tip = TowardTarget(tip);
    t->Step(tip);
    for (size_t k = 0; k < nodes.size(); ++k) {
      worst = std::max(worst, (t->positions()[nodes[k]] - (tip + offset[k])).norm());
    }
  }
  EXPECT_LT(worst, kTipTolerance) << "a grasped node strayed " << worst * 1e3 << " mm from the tip";
  EXPECT_LT((tip - scene().target).norm(), 1e-9) << "150 steps should reach the target";
}

TEST_P(Conformance, MaxStrainRisesWhenStretched) {
  auto t = Make();
  const double rest = MaxStrain(t->lattice(), t->positions());
  EXPECT_TRUE(std::isfinite(rest));
  EXPECT_LT(rest, 0.1) << "the rest shape is already stretched by more than 10%";
  Retract(*t, 100);
  const double pulled = MaxStrain(t->lattice(), t->positions());
  EXPECT_TRUE(std::isfinite(pulled));
  EXPECT_GT(pulled, rest + 0.05) << "retracting 4 cm should stretch some link by more than 5%";
  const std::vector<double> per_node = NodeStrain(t->lattice(), t->positions());
  EXPECT_DOUBLE_EQ(*std::max_element(per_node.begin(), per_node.end()), std::max(pulled, 0.0));
}

// No backend may blow up under extreme stretch (docs/task.md: the grasp slips free past
// a strain limit, but the physics must stay bounded until then and beyond).
TEST_P(Conformance, ExtremeStretchStaysFinite) {
  auto t = Make();
  int centre = 0;
  const std::vector<int> nodes = GraspNodes(*t, &centre);
  Eigen::Vector3d tip = t->positions()[centre];
  t->Grasp(nodes, tip);
  const Eigen::Vector3d far = scene().workspace.max;  // the far top corner of the workspace
  for (int s = 0; s < 300; ++s) {
    const Eigen::Vector3d d = far - tip;
    tip += d.cwiseMax(-scene().task.step).cwiseMin(scene().task.step);
    t->Step(tip);
  }
  // Far past the tear strain (1.0): several hundred per cent, the range the task's slip limit
  // (12) is there to bound. (A stiffer membrane spreads the pull: the xpbd sheet reaches
  // ~4.3, Simbody's ~6.)
  EXPECT_GT(MaxStrain(t->lattice(), t->positions()), 3.0) << "the pull should be extreme";
  for (const auto& p : t->positions()) ASSERT_TRUE(p.allFinite());
  EXPECT_TRUE(std::isfinite(t->KineticEnergy()));
  t->Release();
  for (int s = 0; s < 100; ++s) t->Step(tip);
  for (const auto& p : t->positions()) ASSERT_TRUE(p.allFinite()) << "after releasing the stretch";
  double extent = 0;
  for (const auto& p : t->positions()) extent = std::max(extent, p.norm());
  EXPECT_LT(extent, 1.0) << "a node flew " << extent << " m from the kidney";
}

// Grasps at awkward places (beside the attachment, a free edge, mid-flap) and drags toward a far
// workspace corner or into the kidney for 300 steps, releases and lets it fall: the flap must come
// back to rest near the kidney. (The Simbody backend once flung a released, 6x stretched flap
// through the kidney and gained energy from there.)
TEST_P(Conformance, DragAnywhereThenReleaseComesBackToRest) {
  auto t = Make();
  const FlapLattice& L = t->lattice();
  const Scene& sc = scene();
  const Eigen::Vector3d into_kidney =
      sc.kidney.centre + Eigen::Vector3d(0.7 * sc.kidney.semi_axes.x(), 0, 0);
  const Eigen::Vector3d corner(sc.workspace.min.x(), sc.workspace.min.y(), sc.workspace.max.z());
  const std::vector<std::pair<int, Eigen::Vector3d>> cases = {
      {L.Index(L.nx / 2, L.ny - 1), corner},
      {L.Index(1, L.ny / 2), into_kidney},
      {L.Index(L.nx / 4, L.ny / 4), sc.workspace.max},
  };
  for (const auto& [node, goal] : cases) {
    t->Restore(t->rest_state());
    std::vector<int> nodes;
    for (int i = 0; i < L.size(); ++i) {
      if (!L.is_pinned[i] &&
          (t->positions()[i] - t->positions()[node]).norm() <= sc.task.capture_radius) {
        nodes.push_back(i);
      }
    }
    Eigen::Vector3d tip = t->positions()[node];
    t->Grasp(nodes, tip);
    for (int s = 0; s < 300; ++s) {
      tip += (goal - tip).cwiseMax(-sc.task.step).cwiseMin(sc.task.step);
      t->Step(tip);
    }
    t->Release();
    for (int s = 0; s < 300; ++s) t->Step(tip);
    double farthest = 0;
    for (const auto& p : t->positions()) {
      ASSERT_TRUE(p.allFinite()) << "node " << node;
      farthest = std::max(farthest, (p - sc.kidney.centre).norm());
    }
    EXPECT_LT(t->KineticEnergy(), 1e-3) << "grasp at node " << node << " still moving fast";
    EXPECT_LT(farthest, 0.15) << "grasp at node " << node << ": a node ended " << farthest
                              << " m from the kidney";
    EXPECT_LT(MaxStrain(L, t->positions()), 1.0) << "grasp at node " << node;
  }
}

TEST_P(Conformance, ReleaseThenRestoreReturnsExactlyToRest) {
  auto t = Make();
  Retract(*t, 80);
  t->Release();
  EXPECT_TRUE(t->grasped().empty());
  for (int s = 0; s < 20; ++s) t->Step(Eigen::Vector3d::Zero());  // released: falls back
  for (const auto& p : t->positions()) ASSERT_TRUE(p.allFinite());
  t->Restore(t->rest_state());
  ExpectBitIdentical(t->positions(), t->rest_state().x, "positions after Restore(rest_state())");
  EXPECT_TRUE(t->grasped().empty());
  EXPECT_LT(t->KineticEnergy(), RestKineticEnergyBound(*t));
}

TEST_P(Conformance, EnergyDoesNotGrowWithoutInput) {
  auto t = Make();
  const double bound = RestKineticEnergyBound(*t);
  double peak = 0;
  for (int s = 0; s < 200; ++s) {
    t->Step(Eigen::Vector3d::Zero());
    peak = std::max(peak, t->KineticEnergy());
  }
  EXPECT_LT(peak, bound) << "kinetic energy rose to " << peak << " J with nothing grasped";
  // And it stays where it rested.
  double moved = 0;
  for (int i = 0; i < t->lattice().size(); ++i) {
    moved = std::max(moved, (t->positions()[i] - t->rest_state().x[i]).norm());
  }
  EXPECT_LT(moved, 0.5e-3) << "a node drifted " << moved * 1e3 << " mm from rest in 200 steps";
}

TEST_P(Conformance, RepeatRunsAreBitIdentical) {
  auto a = Make();
  auto b = Make();
  ExpectBitIdentical(a->positions(), b->positions(), "rest shapes of two identical builds");
  Retract(*a, 70);
  Retract(*b, 70);
  ExpectBitIdentical(a->positions(), b->positions(), "after the same 70 grasped steps");
  EXPECT_EQ(a->KineticEnergy(), b->KineticEnergy());
}

TEST_P(Conformance, SaveRestoreMidRunReproducesTheContinuation) {
  auto t = Make();
  int centre = 0;
  const std::vector<int> nodes = GraspNodes(*t, &centre);
  Eigen::Vector3d tip = t->positions()[centre];
  t->Grasp(nodes, tip);
  for (int s = 0; s < 40; ++s) t->Step(tip = TowardTarget(tip));
  const TissueState saved = t->Save();
  const Eigen::Vector3d saved_tip = tip;
  EXPECT_EQ(saved.grasped, t->grasped());
  for (int s = 0; s < 40; ++s) t->Step(tip = TowardTarget(tip));
  const std::vector<Eigen::Vector3d> first = t->positions();
  const double first_ke = t->KineticEnergy();

  // Disturb everything, then restore and replay the same 40 steps.
  t->Release();
  t->Restore(t->rest_state());
  for (int s = 0; s < 10; ++s) t->Step(Eigen::Vector3d::Zero());
  t->Restore(saved);
  EXPECT_EQ(t->grasped(), saved.grasped);
  tip = saved_tip;
  for (int s = 0; s < 40; ++s) t->Step(tip = TowardTarget(tip));
  ExpectBitIdentical(first, t->positions(), "continuation after Restore(Save())");
  EXPECT_EQ(first_ke, t->KineticEnergy());

  // A state restores into a second instance too.
  auto other = Make();
  other->Restore(saved);
  tip = saved_tip;
  for (int s = 0; s < 40; ++s) other->Step(tip = TowardTarget(tip));
  ExpectBitIdentical(first, other->positions(), "continuation in another instance");
}

TEST_P(Conformance, RestoreRefusesAStateOfAnotherSize) {
  auto t = Make();
  TissueState wrong = t->rest_state();
  wrong.x.pop_back();
  wrong.v.pop_back();
  EXPECT_THROW(t->Restore(wrong), Error);
}

TEST_P(Conformance, OutOfBoundsParametersAreRefusedNamingTheParameter) {
  const std::string backend = GetParam();
  Parameters p = LoadBackendParameters(backend, DefaultParametersPath(backend));
  ASSERT_FALSE(p.specs().empty());
  for (const ParameterSpec& s : p.specs()) {
    EXPECT_LE(s.lower, s.fallback) << s.name;
    EXPECT_LE(s.fallback, s.upper) << s.name;
    EXPECT_FALSE(s.unit.empty()) << s.name << " has no unit";
    EXPECT_FALSE(s.meaning.empty()) << s.name << " is undocumented";
    for (double bad : {s.lower - 1 - std::abs(s.lower), s.upper + 1 + std::abs(s.upper),
                       std::numeric_limits<double>::quiet_NaN()}) {
      try {
        p.Set(s.name, bad);
        ADD_FAILURE() << backend << ": " << s.name << " = " << bad << " was accepted";
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(s.name), std::string::npos) << e.what();
      }
    }
  }
  // The same from a calibration file: the message names the file and the key.
  const ParameterSpec& first = p.specs().front();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("rb_conformance_" + backend + ".yaml");
  {
    std::ofstream out(path);
    out << "backend: " << backend << "\nparameters:\n  " << first.name << ": "
        << first.upper + 1 + std::abs(first.upper) << "\n";
  }
  try {
    LoadBackendParameters(backend, path);
    ADD_FAILURE() << "an out-of-range " << first.name << " in a YAML file was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(first.name), std::string::npos) << what;
    EXPECT_NE(what.find(path.filename().string()), std::string::npos) << what;
  }
  std::filesystem::remove(path);
  // Unknown names are refused too.
  EXPECT_THROW(p.Set("no_such_parameter", 1), Error);
}

TEST_P(Conformance, ShippedParametersAreWithinBoundsAndBuild) {
  const std::string backend = GetParam();
  const Parameters p = LoadBackendParameters(backend, DefaultParametersPath(backend));
  for (const ParameterSpec& s : p.specs()) {
    EXPECT_GE(p.Get(s.name), s.lower) << s.name;
    EXPECT_LE(p.Get(s.name), s.upper) << s.name;
  }
  auto t = MakeBackend(backend, scene(), p);
  EXPECT_EQ(t->name(), backend);
  EXPECT_GT(t->step_duration(), 0);
  EXPECT_EQ(int(t->positions().size()), t->lattice().size());
}

INSTANTIATE_TEST_SUITE_P(AllBackends, Conformance, ::testing::ValuesIn(BackendNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace rb
