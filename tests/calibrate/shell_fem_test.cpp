// Validation of the phantom reference FEM: a cantilever strip under gravity against
// Euler-Bernoulli beam theory at small strain, and mesh convergence of the phantom's markers.
#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/calibrate/phantom.h"
#include "retractbench/calibrate/shell_fem.h"

namespace rb {
namespace {

// Tip deflection of a strip of length L clamped at u = 0 (two fixed node columns, u = -h and 0).
double CantileverTip(double h, const ShellMaterial& mat, double length, double width) {
  const int nu = static_cast<int>(std::lround(length / h)) + 2;
  const int nv = static_cast<int>(std::lround(width / h)) + 1;
  std::vector<Eigen::Vector3d> ref;
  for (int iv = 0; iv < nv; ++iv)
    for (int iu = 0; iu < nu; ++iu) ref.emplace_back((iu - 1) * h, iv * h, 0);
  ShellFem fem(nu, nv, {-h, 0}, {length, width}, ref, mat);
  for (int iv = 0; iv < nv; ++iv)
    for (int iu = 0; iu < 2; ++iu) fem.Fix(fem.Index(iu, iv), ref[fem.Index(iu, iv)]);
  const ShellSolveReport r = fem.Solve();
  EXPECT_TRUE(r.converged) << r.iterations << " iterations, residual " << r.max_force << " N";
  double tip = 0;
  for (int iv = 0; iv < nv; ++iv) tip += fem.positions()[fem.Index(nu - 1, iv)].z();
  return -tip / nv;
}

TEST(ShellFem, CantileverUnderGravityMatchesEulerBernoulli) {
  // A 3 mm strip of 70 kPa silicone sags far beyond small strain (its gravity-bending length is
  // 17 mm), so the beam test uses a 1000x stiffer sheet: tip deflection ~1.3% of the length.
  ShellMaterial mat;
  mat.youngs_modulus = 70e6;
  mat.poisson_ratio = 0;  // so the plate's D*w equals the beam's E*I exactly
  const double length = 0.08, width = 0.01, g = 9.81;
  const double q = mat.density * g * mat.thickness * width;                       // N/m
  const double ei = mat.youngs_modulus * width * std::pow(mat.thickness, 3) / 12;  // N m^2
  const double expected = q * std::pow(length, 4) / (8 * ei);                      // ~1.0 mm
  ASSERT_LT(expected / length, 0.02) << "small strain";
  const double coarse = CantileverTip(2.5e-3, mat, length, width);
  const double fine = CantileverTip(1.25e-3, mat, length, width);
  RecordProperty("expected_mm", std::to_string(expected * 1e3));
  RecordProperty("coarse_mm", std::to_string(coarse * 1e3));
  RecordProperty("fine_mm", std::to_string(fine * 1e3));
  EXPECT_NEAR(fine, expected, 0.04 * expected) << "coarse " << coarse * 1e3 << " mm, fine " << fine * 1e3 << " mm";
  EXPECT_LT(std::abs(fine - expected), std::abs(coarse - expected) + 1e-6);
}

TEST(ShellFem, CantileverDeflectionScalesInverselyWithStiffness) {
  ShellMaterial soft;
  soft.youngs_modulus = 70e6;
  soft.poisson_ratio = 0.3;
  ShellMaterial stiff = soft;
  stiff.youngs_modulus *= 2;
  const double a = CantileverTip(2.5e-3, soft, 0.06, 0.01), b = CantileverTip(2.5e-3, stiff, 0.06, 0.01);
  EXPECT_NEAR(a / b, 2.0, 0.04);  // linear regime
}

TEST(ShellFem, PhantomMarkersConvergeUnderMeshRefinement) {
  const Scene scene = LoadScene(DefaultScenePath());
  PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  protocol.grasp_points = {protocol.grasp_points[0]};
  protocol.steps = 2;
  protocol.step_length = 8e-3;
  std::vector<std::vector<Eigen::Vector3d>> runs;
  for (double h : {5e-3, 3.5e-3, 2.5e-3}) {
    PhantomOptions options;
    options.noise_sigma = 0;
    options.element_size = h;
    const PhantomMeasurements m = SynthesizePhantom(scene, protocol, options, "test");
    std::vector<Eigen::Vector3d> all = m.rest;
    for (const auto& step : m.grasps[0].markers) all.insert(all.end(), step.begin(), step.end());
    runs.push_back(all);
  }
  auto rms = [](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
    return std::sqrt(s / a.size());
  };
  const double d01 = rms(runs[0], runs[1]), d12 = rms(runs[1], runs[2]);
  RecordProperty("rms_5_vs_3.5_mm", std::to_string(d01 * 1e3));
  RecordProperty("rms_3.5_vs_2.5_mm", std::to_string(d12 * 1e3));
  EXPECT_LT(d12, d01) << "5 vs 3.5 mm: " << d01 * 1e3 << " mm; 2.5 vs 1.25 mm: " << d12 * 1e3 << " mm";
  EXPECT_LT(d12, 0.6e-3) << "the 3.5 mm grid is within 0.6 mm of the shipped 2.5 mm one";
}

// A 30 x 20 mm flap lying flat on a table (a vast, low "kidney"), pinned along x = 0, grasped
// 22 mm from the pinned edge and pulled back over itself and up towards a target, as the
// phantom's (25, 15) grasp is: the case whose 2.5 mm increments on a 1.25 mm grid folded a
// bending stencil and stopped Newton ("no descent direction").
struct PulledFlap {
  Scene scene;
  PhantomProtocol protocol;
  PhantomOptions options;
};
PulledFlap MakePulledFlap() {
  PulledFlap f;
  f.scene = LoadScene(DefaultScenePath());
  f.scene.fat.x_min = 0;
  f.scene.fat.x_max = 30e-3;
  f.scene.fat.y_min = -10e-3;
  f.scene.fat.y_max = 10e-3;
  f.scene.kidney.centre = {0, 0, -1};
  f.scene.kidney.semi_axes = {10, 10, 1};
  f.scene.tumour.centre = {0, 0, -5};
  f.scene.tumour.radius = 1e-3;
  f.scene.target = {-30e-3, 0, 20e-3};
  f.protocol.grasp_points = {{22e-3, 0}};
  f.protocol.markers = {{10e-3, 0}, {15e-3, 5e-3}, {28e-3, -8e-3}};
  f.protocol.steps = 2;
  f.protocol.step_length = 2.5e-3;
  f.options.noise_sigma = 0;
  f.options.element_size = 1.25e-3;
  return f;
}
std::vector<Eigen::Vector3d> PullFlap(const PulledFlap& f, double max_increment) {
  PhantomOptions options = f.options;
  options.max_increment = max_increment;
  ShellFem fem = MakePhantomFem(f.scene, options);
  const std::vector<Eigen::Vector3d> rest = fem.positions();
  RunPhantomGrasp(fem, rest, f.scene, f.protocol, options, f.protocol.grasp_points[0], nullptr);
  return fem.positions();
}

TEST(ShellFem, FineGridEquilibriumDoesNotDependOnTheLoadIncrement) {
  const PulledFlap flap = MakePulledFlap();
  const std::vector<Eigen::Vector3d> coarse = PullFlap(flap, 2.5e-3), fine = PullFlap(flap, 0.25e-3);
  double worst = 0;
  for (size_t i = 0; i < coarse.size(); ++i) worst = std::max(worst, (coarse[i] - fine[i]).norm());
  RecordProperty("max_node_difference_mm", std::to_string(worst * 1e3));
  EXPECT_LT(worst, 1e-6) << "2.5 mm vs 0.25 mm increments: nodes up to " << worst * 1e3 << " mm apart";
}

TEST(ShellFem, AFoldedStartIsReportedNotThrown) {
  ShellMaterial mat;
  const double h = 2.5e-3;
  std::vector<Eigen::Vector3d> ref;
  for (int iv = 0; iv < 5; ++iv)
    for (int iu = 0; iu < 5; ++iu) ref.emplace_back(iu * h, iv * h, 0);
  ShellFem fem(5, 5, {0, 0}, {4 * h, 4 * h}, ref, mat);
  for (int iv = 0; iv < 5; ++iv) fem.Fix(fem.Index(0, iv), ref[fem.Index(0, iv)]);
  std::vector<Eigen::Vector3d> folded = ref;
  // Node (3, 2) folded back almost onto node (1, 2): the chord across (2, 2) shrinks to 0.2.
  folded[fem.Index(3, 2)] = ref[fem.Index(1, 2)] + Eigen::Vector3d(0.5 * h, 0, 0.2 * h);
  fem.set_positions(folded);
  ShellSolveReport r;
  ASSERT_NO_THROW(r = fem.Solve());
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.failure.find("folded"), std::string::npos) << r.failure;
  EXPECT_TRUE(std::isinf(fem.Energy(folded)));
  EXPECT_TRUE(std::isfinite(fem.Energy(ref)));
}

TEST(ShellFem, ANodeInTheGrooveBetweenTwoObstaclesReachesEquilibrium) {
  // A 3 x 3 patch pinned round its edge; its one free node, the centre, lies over the groove
  // between two equal spheres and is pressed by both. With a penalty on the distance to the
  // nearer obstacle only, the contact force jumped from one sphere's normal to the other's
  // across the groove and Newton could not converge there (as on the 0.83 mm phantom's rest
  // state); with one penalty per obstacle the force is smooth and symmetric.
  ShellMaterial mat;
  const double h = 2.5e-3, offset = 0.5 * mat.thickness, radius = 5e-3;
  std::vector<Eigen::Vector3d> ref;
  for (int iv = 0; iv < 3; ++iv)
    for (int iu = 0; iu < 3; ++iu) ref.emplace_back((iu - 1) * h, (iv - 1) * h, 0);
  ShellFem fem(3, 3, {-h, -h}, {h, h}, ref, mat);
  for (int i = 0; i < fem.size(); ++i)
    if (i != fem.Index(1, 1)) fem.Fix(i, ref[i]);
  // Centres 3 mm either side of the centre node, which starts 0.1 mm inside both contact offsets.
  const double zc = -std::sqrt(std::pow(radius + offset - 0.1e-3, 2) - 9e-6);
  fem.AddObstacle(Sphere{{-3e-3, 0, zc}, radius});
  fem.AddObstacle(Sphere{{3e-3, 0, zc}, radius});
  const ShellSolveReport r = fem.Solve();
  EXPECT_TRUE(r.converged) << r.iterations << " iterations, residual " << r.max_force << " N: " << r.failure;
  const Eigen::Vector3d centre = fem.positions()[fem.Index(1, 1)];
  EXPECT_NEAR(centre.x(), 0, 1e-9) << "the two spheres push the centre node equally";
  EXPECT_GT(centre.z(), 0) << "lifted by the contact";
}

}  // namespace
}  // namespace rb
