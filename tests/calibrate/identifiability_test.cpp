// Identifiability: measurements made by a backend itself with known parameters are fitted back
// from a start far from the truth: on both backends every calibrated parameter, from noisy
// markers, on the shipped lattice.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/phantom.h"

namespace rb {
namespace {

struct Case {
  std::string backend;
  int hold_steps = 0;                          // env steps held at each displacement
  std::map<std::string, double> factor;        // start = truth * factor
  std::map<std::string, double> tolerance;     // relative, per fitted parameter
};

// The backend's shipped (calibrated) set on its shipped lattice makes the markers of all
// four grasp points at two displacements (7.5 and 15 mm toward the target), plus 0.5 mm Gaussian
// tracking noise per axis as the phantom has; the fit starts a factor 1.6-2 off on every
// calibrated parameter (up or down) and must come back within the case's tolerances. Friction is
// the weakest: only nodes sliding on the kidney feel it.
void FitsBackFromNoisyMarkers(const Case& c) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Parameters truth = LoadBackendParameters(c.backend, DefaultParametersPath(c.backend));
  // The shipped lattice is the spec's default: 21 x 21 on Bullet's, 17 x 17 on Simbody's.
  ASSERT_EQ(truth.GetInt("nodes_x"), int(truth.Spec("nodes_x").fallback));
  ASSERT_EQ(truth.GetInt("nodes_y"), int(truth.Spec("nodes_y").fallback));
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
  options.replay.hold_steps = c.hold_steps;
  options.replay.equilibrium_speed_mm_s = 0;  // the fixed hold these cases were sized for
  options.grid_levels = 0;  // the start is within the compass search's reach
  options.search_evaluations = 150;
  options.search_min_step = 1.02;
  options.relative_step = 1e-2;  // the stages these cases were sized for
  options.max_iterations = 25;
  MarkerPositions x = SimulateProtocol(c.backend, scene, truth, m, options.replay);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5e-3);
  for (Eigen::Vector3d& p : x) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  size_t at = m.layout.size();
  m.rest.assign(x.begin(), x.begin() + at);
  for (GraspTrial& t : m.grasps)
    for (size_t k = 0; k < t.displacement.size(); ++k, at += m.layout.size())
      t.markers.emplace_back(x.begin() + at, x.begin() + at + m.layout.size());

  Parameters start = truth;
  for (const auto& [k, f] : c.factor) {
    start.Set(k, truth.Get(k) * f);
    options.names.push_back(k);
  }
  Parameters fitted = start;
  const CalibrationReport r = Calibrate(c.backend, scene, start, m, options, &fitted);
  EXPECT_GT(r.before.overall_mm, 1.2) << "the start must be far from the truth (noise alone: 0.87 mm)";
  EXPECT_LT(r.after.overall_mm, 0.95) << "noise alone is 0.87 mm";
  for (const auto& [k, tol] : c.tolerance) {
    EXPECT_NEAR(fitted.Get(k), truth.Get(k), tol * truth.Get(k))
        << c.backend << " " << k << " from " << start.Get(k) << "; " << r.termination << ", "
        << r.simulations << " simulations, " << r.seconds << " s";
  }
  std::printf("identifiability (%s): %d simulations, %.1f s, RMSE %.3f -> %.3f mm\n",
              c.backend.c_str(), r.simulations, r.seconds, r.before.overall_mm, r.after.overall_mm);
  for (const auto& [k, f] : c.factor)
    std::printf("  %s: truth %.6g start %.6g fitted %.6g\n", k.c_str(), truth.Get(k), start.Get(k), fitted.Get(k));
}

// Measured: 128 simulations, 44 s of CPU; RMSE 1.31 -> 0.86 mm; stretch, shear and D within 3%,
// friction 0.20 for 0.25.
TEST(Identifiability, XpbdAllCalibratedParametersFromNoisyMarkers) {
  FitsBackFromNoisyMarkers(
      {"xpbd", 40,
       {{"stretch_stiffness", 1.8}, {"shear_stiffness", 0.55}, {"plate_bending", 1.6}, {"friction", 0.5}},
       {{"stretch_stiffness", 0.10}, {"shear_stiffness", 0.10}, {"plate_bending", 0.10}, {"friction", 0.4}}});
}

// Simbody's flap is dynamic (mass damping 5/s): it holds each displacement for the 60 steps the
// phantom calibration uses. The stiffer start would need more substeps, so the membrane starts
// soft and the shear and bending stiff. Measured: 214 simulations, 36 s of CPU; RMSE 1.22 ->
// 0.86 mm; stretch, shear and D within 4%, friction 0.90 for 1.39 (as on xpbd, the weakest).
TEST(Identifiability, SimbodyAllCalibratedParametersFromNoisyMarkers) {
  FitsBackFromNoisyMarkers(
      {"simbody", 60,
       {{"stretch_stiffness", 0.5}, {"shear_stiffness", 1.8}, {"plate_bending", 1.8}, {"friction", 0.5}},
       {{"stretch_stiffness", 0.10}, {"shear_stiffness", 0.10}, {"plate_bending", 0.10}, {"friction", 0.4}}});
}

}  // namespace
}  // namespace rb
