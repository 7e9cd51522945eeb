// Identifiability: measurements made by a backend itself with known parameters are fitted back
// from a start far from the truth. Bullet: every calibrated parameter, noisy markers, the shipped
// lattice. Simbody (slower per step): the two stiffnesses, noise-free, a coarse lattice.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/phantom.h"

namespace rb {
namespace {

struct Case {
  std::string backend;
  std::map<std::string, double> truth, start;
};

void FitsBack(const Case& c) {
  const Scene scene = LoadScene(DefaultScenePath());
  Parameters base = LoadBackendParameters(c.backend, DefaultParametersPath(c.backend));
  base.Set("nodes_x", 15);  // 5 mm: every grasp point has a node within the capture radius
  base.Set("nodes_y", 13);
  const PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  PhantomMeasurements m;
  for (int i : {0, 2, 4, 10, 12, 14, 20, 22, 24}) m.layout.push_back(protocol.markers[i]);
  for (int g : {0, 1}) {  // (15, 0) and (25, 15) mm: on lattice nodes
    GraspTrial t;
    t.point = protocol.grasp_points[g];
    t.displacement = {{-3e-3, 0, 6e-3}, {-6e-3, 0, 12e-3}};
    m.grasps.push_back(t);
  }
  Parameters truth = base;
  for (const auto& [k, v] : c.truth) truth.Set(k, v);
  CalibrationOptions options;
  // Long enough for the flap to come to rest at each displacement, as the quasi-static FEM's
  // markers are: Bullet's position-based sheet is fitted back with 40 steps; Simbody's (mass damping
  // 5/s, a 0.2 s time constant) did not, and a fit of its still-moving flap stopped on a valley
  // where membrane stiffness and bending trade off (54 N/m, 4.2e-5 N m for 80, 5e-5). With the
  // vectorised forces and the corrected kidney contact gradient, 160 steps stopped on such a valley
  // again (D 5.35e-5 for 5e-5, RMSE 0.14 mm); 320 steps fit both back.
  options.replay.hold_steps = c.backend == "simbody" ? 320 : 40;
  options.relative_step = 5e-2;
  options.search_min_step = 1.01;
  const MarkerPositions x = SimulateProtocol(c.backend, scene, truth, m, options.replay);
  size_t at = 0;
  m.rest.assign(x.begin(), x.begin() + m.layout.size());
  at = m.layout.size();
  for (GraspTrial& t : m.grasps)
    for (size_t k = 0; k < t.displacement.size(); ++k, at += m.layout.size())
      t.markers.emplace_back(x.begin() + at, x.begin() + at + m.layout.size());

  Parameters start = base;
  for (const auto& [k, v] : c.start) {
    start.Set(k, v);
    options.names.push_back(k);
  }
  Parameters fitted = start;
  const CalibrationReport r = Calibrate(c.backend, scene, start, m, options, &fitted);
  EXPECT_GT(r.before.overall_mm, 0.5) << "the start must be far from the truth";
  EXPECT_LT(r.after.overall_mm, 0.05);
  for (const auto& [k, v] : c.truth)
    EXPECT_NEAR(fitted.Get(k), v, 0.05 * v) << c.backend << " " << k << " from " << c.start.at(k) << "; "
                                            << r.termination << ", " << r.seconds << " s";
}

// Bullet, every calibrated parameter, on the shipped 21 x 21 lattice, from noisy measurements:
// the shipped (calibrated) set makes the markers of all four grasp points at two displacements
// (7.5 and 15 mm toward the target), plus 0.5 mm Gaussian tracking noise per axis as the phantom
// has; the fit starts a factor 1.6-2 off on every parameter (up or down) and must come back within
// the tolerances below. Friction is the weakest: only nodes sliding on the kidney feel it.
// Measured: 128 simulations, 44 s of CPU; RMSE 1.31 -> 0.86 mm; stretch, shear and D within 3%,
// friction 0.20 for 0.25.
TEST(Identifiability, BulletAllCalibratedParametersFromNoisyMarkers) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Parameters truth = LoadBackendParameters("bullet", DefaultParametersPath("bullet"));
  ASSERT_EQ(truth.GetInt("nodes_x"), 21);
  const PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  PhantomMeasurements m;
  m.layout = protocol.markers;
  for (const Eigen::Vector2d& point : protocol.grasp_points) {
    GraspTrial t;
    t.point = point;
    const Eigen::Vector3d at(point.x(), point.y(), CastHeight(scene, point.x(), point.y()));
    const Eigen::Vector3d toward = (scene.target - at).normalized();
    t.displacement = {7.5e-3 * toward, 15e-3 * toward};
    m.grasps.push_back(t);
  }
  CalibrationOptions options;
  options.replay.hold_steps = 40;
  options.grid_levels = 0;  // the start is within the compass search's reach
  options.search_min_step = 1.02;
  MarkerPositions x = SimulateProtocol("bullet", scene, truth, m, options.replay);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5e-3);
  for (Eigen::Vector3d& p : x) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  size_t at = m.layout.size();
  m.rest.assign(x.begin(), x.begin() + at);
  for (GraspTrial& t : m.grasps)
    for (size_t k = 0; k < t.displacement.size(); ++k, at += m.layout.size())
      t.markers.emplace_back(x.begin() + at, x.begin() + at + m.layout.size());

  const std::map<std::string, double> factor = {
      {"stretch_stiffness", 1.8}, {"shear_stiffness", 0.55}, {"plate_bending", 1.6}, {"friction", 0.5}};
  const std::map<std::string, double> tolerance = {
      {"stretch_stiffness", 0.10}, {"shear_stiffness", 0.10}, {"plate_bending", 0.10}, {"friction", 0.4}};
  Parameters start = truth;
  for (const auto& [k, f] : factor) start.Set(k, truth.Get(k) * f);
  Parameters fitted = start;
  const CalibrationReport r = Calibrate("bullet", scene, start, m, options, &fitted);
  EXPECT_GT(r.before.overall_mm, 1.2) << "the start must be far from the truth (noise alone: 0.87 mm)";
  EXPECT_LT(r.after.overall_mm, 0.95) << "noise alone is 0.87 mm";
  for (const auto& [k, tol] : tolerance) {
    EXPECT_NEAR(fitted.Get(k), truth.Get(k), tol * truth.Get(k))
        << k << " from " << start.Get(k) << "; " << r.termination << ", " << r.simulations
        << " simulations, " << r.seconds << " s";
  }
  std::printf("identifiability: %d simulations, %.1f s, RMSE %.3f -> %.3f mm\n", r.simulations,
              r.seconds, r.before.overall_mm, r.after.overall_mm);
  for (const auto& [k, f] : factor)
    std::printf("  %s: truth %.6g start %.6g fitted %.6g\n", k.c_str(), truth.Get(k), start.Get(k), fitted.Get(k));
}

TEST(Identifiability, SimbodyStiffnessesAreFittedBack) {
  FitsBack({"simbody", {{"stretch_stiffness", 80}, {"plate_bending", 5e-5}},
            {{"stretch_stiffness", 240}, {"plate_bending", 1.6e-5}}});
}

}  // namespace
}  // namespace rb
