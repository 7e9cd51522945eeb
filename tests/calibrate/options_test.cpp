// The calibration options, built in code, are checked by the function that takes them.
#include <gtest/gtest.h>

#include <functional>

#include "retractbench/backends/parameters.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/equilibria.h"
#include "retractbench/calibrate/phantom.h"
#include "retractbench/calibrate/replay.h"
#include "retractbench/calibrate/shell_fem.h"
#include "retractbench/common/error.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

using testing::ExpectError;

TEST(CalibrateOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(CalibrationOptions().IsValid(&why)) << why;
  EXPECT_TRUE(EquilibriumCheckOptions().IsValid(&why)) << why;
  EXPECT_TRUE(PhantomOptions().IsValid(&why)) << why;
  EXPECT_TRUE(ShellFemOptions().IsValid(&why)) << why;
  EXPECT_TRUE(ShellMaterial().IsValid(&why)) << why;
  EXPECT_TRUE(ReplayOptions().IsValid(&why)) << why;
}

TEST(CalibrateOptions, CalibrateRefusesABadFieldNamingIt) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Parameters start = LoadBackendParameters("xpbd", DefaultParametersPath("xpbd"));
  const std::vector<std::pair<std::string, std::function<void(CalibrationOptions&)>>> table = {
      {"relative_step", [](CalibrationOptions& o) { o.relative_step = 0; }},
      {"huber_mm", [](CalibrationOptions& o) { o.huber_mm = -1; }},
      {"occlusion_mm", [](CalibrationOptions& o) { o.occlusion_mm = -1; }},
      {"grid_levels", [](CalibrationOptions& o) { o.grid_levels = -1; }},
      {"grid_spacing", [](CalibrationOptions& o) { o.grid_spacing = 1; }},
      {"search_min_step", [](CalibrationOptions& o) { o.search_min_step = 3; }},
      {"search_evaluations", [](CalibrationOptions& o) { o.search_evaluations = -1; }},
      {"max_iterations", [](CalibrationOptions& o) { o.max_iterations = -1; }},
      {"function_tolerance", [](CalibrationOptions& o) { o.function_tolerance = 0; }},
      {"fit_floor", [](CalibrationOptions& o) { o.fit_floor = 1; }},
      {"replay.hold_steps", [](CalibrationOptions& o) { o.replay.hold_steps = -1; }},
      {"replay.equilibrium_speed_mm_s", [](CalibrationOptions& o) { o.replay.equilibrium_speed_mm_s = -1; }},
      {"replay.quiet_steps", [](CalibrationOptions& o) { o.replay.quiet_steps = 0; }},
      {"replay.max_hold_steps", [](CalibrationOptions& o) { o.replay.max_hold_steps = o.replay.hold_steps - 1; }},
  };
  for (const auto& [field, spoil] : table) {
    CalibrationOptions o;
    spoil(o);
    Parameters fitted = start;
    ExpectError([&] { Calibrate("xpbd", scene, start, PhantomMeasurements{}, o, &fitted); },
                "calibrate: " + field + ": expected");
  }
}

TEST(CalibrateOptions, PhantomShellFemReplayAndEquilibriaRefuseBadFields) {
  const Scene scene = LoadScene(DefaultScenePath());
  PhantomOptions p;
  p.element_size = 0;
  ExpectError([&] { MakePhantomFem(scene, p); }, "phantom: element_size: expected");
  p = PhantomOptions();
  p.material.poisson_ratio = 0.5;
  ExpectError([&] { MakePhantomFem(scene, p); }, "phantom: material.poisson_ratio: expected");
  p = PhantomOptions();
  p.fem.max_iterations = 0;
  ExpectError([&] { MakePhantomFem(scene, p); }, "phantom: fem.max_iterations: expected");
  p = PhantomOptions();
  p.max_halvings = -1;
  ExpectError([&] { MakePhantomFem(scene, p); }, "phantom: max_halvings: expected");
  p = PhantomOptions();
  p.fem.min_stencil_ratio = 1;
  ExpectError([&] { MakePhantomFem(scene, p); }, "phantom: fem.min_stencil_ratio: expected");

  const std::vector<Eigen::Vector3d> grid(9, Eigen::Vector3d::Zero());
  ShellFemOptions f;
  f.step_tolerance = -1;
  ExpectError([&] { ShellFem(3, 3, {0.0, 0.0}, {1.0, 1.0}, grid, ShellMaterial(), f); }, "shell FEM: step_tolerance: expected");
  ShellMaterial m;
  m.youngs_modulus = 0;
  ExpectError([&] { ShellFem(3, 3, {0.0, 0.0}, {1.0, 1.0}, grid, m); }, "shell FEM: material: youngs_modulus: expected");

  std::unique_ptr<TissueBackend> xpbd = MakeBackend("xpbd", scene);
  ReplayOptions r;
  r.hold_steps = 200000;
  ExpectError([&] { ReplayProtocol(*xpbd, scene, PhantomMeasurements{}, r); }, "calibrate: replay: hold_steps: expected");
  EquilibriumCheckOptions e;
  e.grasps = {-1};
  ExpectError([&] { CompareEquilibria(scene, DefaultPhantomProtocol(scene), *xpbd, e); }, "equilibria: grasps: expected");
  e = EquilibriumCheckOptions();
  e.phantom.noise_sigma = -1;
  ExpectError([&] { CompareEquilibria(scene, DefaultPhantomProtocol(scene), *xpbd, e); },
              "equilibria: phantom.noise_sigma: expected");
}

}  // namespace
}  // namespace rb
