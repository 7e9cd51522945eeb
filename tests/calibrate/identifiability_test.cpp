// Identifiability: measurements made by a backend itself with known parameters (noise-free) are
// fitted back to within 5% from a start far from the truth. Small protocol, coarse lattice.
#include <gtest/gtest.h>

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
  // where membrane stiffness and bending trade off (54 N/m, 4.2e-5 N m for 80, 5e-5).
  options.replay.hold_steps = c.backend == "simbody" ? 160 : 40;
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

// The membrane and bending stiffnesses from a start 3x away on both (the compass search crosses
// the distance, Levenberg-Marquardt polishes).
TEST(Identifiability, BulletStiffnessesAreFittedBack) {
  FitsBack({"bullet", {{"stretch_stiffness", 80}, {"plate_bending", 5e-5}},
            {{"stretch_stiffness", 240}, {"plate_bending", 1.6e-5}}});
}

TEST(Identifiability, SimbodyStiffnessesAreFittedBack) {
  FitsBack({"simbody", {{"stretch_stiffness", 80}, {"plate_bending", 5e-5}},
            {{"stretch_stiffness", 240}, {"plate_bending", 1.6e-5}}});
}

}  // namespace
}  // namespace rb
