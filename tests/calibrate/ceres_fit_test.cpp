// The calibration's smooth path: every displacement held to a quasi-static equilibrium, so that
// Ceres's Levenberg-Marquardt (central differences on log-scaled parameters, Huber loss) can do
// the fitting. On a small lattice and a short protocol, so each case takes seconds.
#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/phantom.h"

namespace rb {
namespace {

const char* kBackend = "xpbd";  // the XPBD solver

// The shipped set on an 11 x 11 lattice.
Parameters SmallSet() {
  Parameters p = LoadBackendParameters(kBackend, DefaultParametersPath(kBackend));
  p.Set("nodes_x", 11);
  p.Set("nodes_y", 11);
  return p;
}

// Two grasps of the phantom protocol (over the tumour and at (25, 15) mm), one 10 mm
// displacement each toward the target, markers left empty.
PhantomMeasurements ShortProtocol(const Scene& scene) {
  const PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  PhantomMeasurements m;
  m.layout = protocol.markers;
  for (int g : {0, 1}) {
    GraspTrial t;
    t.point = protocol.grasp_points[g];
    const Eigen::Vector3d at(t.point.x(), t.point.y(), CastHeight(scene, t.point.x(), t.point.y()));
    t.displacement = {10e-3 * (scene.target - at).normalized()};
    m.grasps.push_back(t);
  }
  return m;
}

// The protocol with markers `x` (MeasuredPositions order) as its measurements.
PhantomMeasurements Measured(PhantomMeasurements m, const MarkerPositions& x) {
  size_t at = m.layout.size();
  m.rest.assign(x.begin(), x.begin() + at);
  for (GraspTrial& t : m.grasps) {
    t.markers.clear();
    for (size_t k = 0; k < t.displacement.size(); ++k, at += m.layout.size())
      t.markers.emplace_back(x.begin() + at, x.begin() + at + m.layout.size());
  }
  return m;
}

double RmsDifferenceMm(const MarkerPositions& a, const MarkerPositions& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / a.size()) * 1e3;
}

TEST(EquilibriumHold, StopsAtRestAndLongerHoldsDoNotMoveTheMarkers) {
  const Scene scene = LoadScene(DefaultScenePath());
  const PhantomMeasurements m = ShortProtocol(scene);
  const Parameters p = SmallSet();
  ReplayOptions eq = EquilibriumReplay();
  HoldStats stats;
  const MarkerPositions x = SimulateProtocol(kBackend, scene, p, m, eq, &stats);
  EXPECT_EQ(stats.readings, 2);
  EXPECT_EQ(stats.capped, 0);
  EXPECT_LT(stats.max_final_speed_mm_s, eq.equilibrium_speed_mm_s);
  EXPECT_GE(stats.held_steps, 2L * eq.hold_steps);
  // A ten times tighter tolerance moves the markers by far less than the fit's finite
  // differences do (test below: ~0.1 mm for 5 % of stiffness): the reading is the equilibrium.
  ReplayOptions tight = eq;
  tight.equilibrium_speed_mm_s /= 10;
  HoldStats tight_stats;
  const MarkerPositions y = SimulateProtocol(kBackend, scene, p, m, tight, &tight_stats);
  EXPECT_EQ(tight_stats.capped, 0);
  EXPECT_GT(tight_stats.held_steps, stats.held_steps);
  EXPECT_LT(RmsDifferenceMm(x, y), 2e-3);
  // The fixed 60-step hold reads the sheet before it is at rest.
  ReplayOptions fixed;
  fixed.hold_steps = 60;
  EXPECT_GT(RmsDifferenceMm(SimulateProtocol(kBackend, scene, p, m, fixed), y), 10 * RmsDifferenceMm(x, y));
}

TEST(EquilibriumHold, ACapTooShortIsCountedAsCapped) {
  const Scene scene = LoadScene(DefaultScenePath());
  ReplayOptions eq = EquilibriumReplay();
  eq.hold_steps = 1;
  eq.max_hold_steps = 2;
  HoldStats stats;
  SimulateProtocol(kBackend, scene, SmallSet(), ShortProtocol(scene), eq, &stats);
  EXPECT_EQ(stats.readings, 2);
  EXPECT_EQ(stats.capped, 2);
  EXPECT_EQ(stats.held_steps, 4);
  EXPECT_GT(stats.max_final_speed_mm_s, eq.equilibrium_speed_mm_s);
}

// d markers / d ln(value) by central differences at two step sizes (10 % and 5 % of the value),
// for the membrane and the bending stiffness of a frictionless sheet (the phantom's physics): on
// equilibria they agree within 12 % (measured: 8 % and 4 %), so Ceres's Jacobian predicts the
// cost's change. With the shipped friction (0.25) they disagree by 20-40 %: position-based
// Coulomb friction makes the equilibrium depend on the path (docs/calibration.md).
TEST(EquilibriumHold, FrictionlessMarkersAreASmoothFunctionOfTheStiffnesses) {
  const Scene scene = LoadScene(DefaultScenePath());
  const PhantomMeasurements m = ShortProtocol(scene);
  Parameters base = SmallSet();
  base.Set("friction", 0);
  for (const std::string name : {"stretch_stiffness", "plate_bending"}) {
    const double k = base.Get(name);
    auto markers = [&](double log_factor) {
      Parameters p = base;
      p.Set(name, k * std::exp(log_factor));
      return SimulateProtocol(kBackend, scene, p, m, EquilibriumReplay());
    };
    auto derivative = [&](double h) {
      const MarkerPositions a = markers(h), b = markers(-h);
      std::vector<double> d;
      for (size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 3; ++c) d.push_back((a[i][c] - b[i][c]) / (2 * h) * 1e3);  // mm per unit ln
      return Eigen::Map<Eigen::VectorXd>(d.data(), d.size()).eval();
    };
    const Eigen::VectorXd coarse = derivative(0.1), fine = derivative(0.05);
    ASSERT_GT(fine.norm(), 1.0) << name;  // the markers do depend on it (mm per unit ln, all coordinates)
    EXPECT_LT((coarse - fine).norm(), 0.12 * fine.norm())
        << name << ": coarse " << coarse.norm() << ", fine " << fine.norm() << ", difference " << (coarse - fine).norm();
  }
}

// Noise-free markers of the 11 x 11 shipped set; from a start 0.6x off in stretch and 1.6x in
// plate bending, Levenberg-Marquardt alone (no grid, no compass search) brings both back, and
// the report carries its iterations, costs, stage gain and covariance. (A start with 0.6x the
// bending lands the grasp over the tumour on another equilibrium branch, 1.6 mm RMS away: a jump
// in the cost that a local method cannot cross; the grid seed picks the branch in real fits.)
TEST(CeresFit, LevenbergMarquardtAloneReturnsFromAPerturbedStart) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Parameters truth = SmallSet();
  const PhantomMeasurements protocol = ShortProtocol(scene);
  const PhantomMeasurements m = Measured(protocol, SimulateProtocol(kBackend, scene, truth, protocol, EquilibriumReplay()));
  Parameters start = truth;
  start.Set("stretch_stiffness", 0.6 * truth.Get("stretch_stiffness"));
  start.Set("plate_bending", 1.6 * truth.Get("plate_bending"));
  CalibrationOptions options;
  options.names = {"stretch_stiffness", "plate_bending"};
  options.grid_levels = 0;
  options.search_evaluations = 0;
  options.max_iterations = 10;
  Parameters fitted = start;
  const CalibrationReport r = Calibrate(kBackend, scene, start, m, options, &fitted);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.lm_successful_steps, 0);
  EXPECT_LT(r.lm_final_cost, 0.01 * r.lm_initial_cost);
  EXPECT_NEAR(fitted.Get("stretch_stiffness") / truth.Get("stretch_stiffness"), 1.0, 0.03);
  EXPECT_NEAR(fitted.Get("plate_bending") / truth.Get("plate_bending"), 1.0, 0.05);
  EXPECT_LT(r.after.overall_mm, 0.05);
  EXPECT_GT(r.before.overall_mm, 0.3);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].name, "levenberg-marquardt");
  EXPECT_NEAR(r.stages[0].share, 1.0, 0.01);
  EXPECT_EQ(r.stages[0].cost_before, r.start_cost);
  ASSERT_EQ(r.covariance.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(r.covariance[i][i], 0);
    EXPECT_EQ(r.covariance[i][1 - i], r.covariance[1 - i][i]);
    EXPECT_NEAR(r.parameters[i].std_dev, r.parameters[i].after * std::sqrt(r.covariance[i][i]), 1e-12 * r.parameters[i].after);
  }
  const nlohmann::json j = CalibrationReportJson(r);
  EXPECT_EQ(j["ceres"]["iterations"], r.iterations);
  EXPECT_EQ(j["ceres"]["final_cost"], r.lm_final_cost);
  EXPECT_EQ(j["covariance"]["names"][1], "plate_bending");
  EXPECT_EQ(j["covariance"]["matrix"][0][1], r.covariance[0][1]);
  EXPECT_EQ(j["stages"][0]["name"], "levenberg-marquardt");
  EXPECT_EQ(j["hold"]["capped"], 0);
  EXPECT_EQ(j["replay"]["equilibrium_speed_mm_s"], EquilibriumReplay().equilibrium_speed_mm_s);
  const std::string summary = CalibrationSummary(r);
  EXPECT_NE(summary.find("Ceres LM " + std::to_string(r.iterations) + " iterations"), std::string::npos) << summary;
  EXPECT_NE(summary.find("sd of ln(value): stretch_stiffness"), std::string::npos) << summary;
  EXPECT_NE(summary.find("correlations: stretch_stiffness/plate_bending"), std::string::npos) << summary;
}

TEST(CeresFit, DescribeReplayNamesTheHold) {
  ReplayOptions fixed;
  EXPECT_EQ(DescribeReplay(fixed), "hold 60 steps");
  EXPECT_EQ(DescribeReplay(EquilibriumReplay()), "equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps");
}

}  // namespace
}  // namespace rb
